#pragma once
// The live video with its overlays, and the mouse gestures that steer: left-click selects
// the nearest robot, right-click sets a target, right-drag draws a path, Esc cancels a
// drawing, Delete clears the goal. Wheel zooms about the cursor, middle-drag pans,
// double-click fits. The view only emits intents in image pixels; the window turns them into
// loop commands (and micrometres, through the snapshot's ImageToLab).

#include <QImage>
#include <QPointF>
#include <QWidget>

#include <memory>
#include <optional>
#include <vector>

#include "ViewTransform.h"
#include "microsteer/core/OverlayScene.h"
#include "microsteer/pipeline/LoopSnapshot.h"

namespace microsteer::ui {

class VideoView : public QWidget {
    Q_OBJECT
  public:
    explicit VideoView(QWidget* parent = nullptr);

    // Shows this snapshot's frame with `scene` drawn over it. Keeps the snapshot (and so the
    // frame's pixels) alive until the next one.
    void show(std::shared_ptr<const pipeline::LoopSnapshot> snapshot, OverlayScene scene);
    const pipeline::LoopSnapshot* snapshot() const { return snapshot_.get(); }

    const OverlayScene& scene() const { return scene_; }
    OverlayVisibility& visibility() { return visibility_; }
    ViewTransform& transform() { return transform_; }
    const ViewTransform& transform() const { return transform_; }

    // A click selects the nearest robot within this radius (image px); beyond it, the
    // click clears the selection.
    void setSelectRadius_px(double radius_px) { select_radius_px_ = radius_px; }
    void setHintVisible(bool visible);
    bool hintVisible() const { return hint_visible_; }
    // What the view says when it has no frame at all (why nothing runs, or what is opening).
    void setPlaceholder(const QString& text);
    QString placeholder() const { return placeholder_; }
    // Pixels at the top covered by a banner over the video: the corner texts (the HUD) move
    // below it; the picture itself does not move.
    void setTopInset(int inset_px);
    int topInset() const { return top_inset_px_; }
    // The overlay legend (View > Legend): each colour and what it marks.
    void setLegendVisible(bool visible);
    bool legendVisible() const { return legend_visible_; }
    // The path being drawn (image px), empty when not drawing.
    const std::vector<PixelVec>& drawing_px() const { return drawing_px_; }

  public slots:
    void fitToWindow();
    void cancelDrawing();

  signals:
    // Left-click near a detection: its position (image px) and the particle id.
    void robotSelected(PixelVec at_px, int particle);
    void selectionCleared();
    void targetRequested(PixelVec at_px);
    void pathDrawn(std::vector<PixelVec> points_px);
    void goalClearRequested();
    void cursorMoved(std::optional<PixelVec> at_px);
    void userInteracted();

  protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

  private:
    QSize imageSize() const;
    // The image pixel under a widget point, moved onto the image when it lies outside.
    PixelVec toImageInside(QPointF widget_point) const;
    void clickSelect(QPointF widget_point);
    void paintHint(QPainter& painter);
    void paintDrawing(QPainter& painter);
    void paintLegend(QPainter& painter);

    std::shared_ptr<const pipeline::LoopSnapshot> snapshot_;
    QImage image_;  // views snapshot_->frame's pixels
    OverlayScene scene_;
    OverlayVisibility visibility_;
    ViewTransform transform_;
    bool follow_fit_{true};  // refit on resize until the user zooms or pans
    double select_radius_px_{30.0};
    bool hint_visible_{true};
    QString placeholder_;
    int top_inset_px_{0};
    bool legend_visible_{false};

    bool panning_{false};
    QPointF last_pan_point_;
    bool right_down_{false};
    bool drawing_{false};
    QPointF right_press_point_;
    std::vector<PixelVec> drawing_px_;
};

}  // namespace microsteer::ui
