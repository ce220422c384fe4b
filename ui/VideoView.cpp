#include "VideoView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "FrameImage.h"
#include "OverlayPainterQt.h"
#include "SnapshotScene.h"
#include "microsteer/pipeline/OverlayBuilder.h"

namespace microsteer::ui {
namespace {

// A right-button press that moves less than this is a click (a target), not a drawing.
constexpr double kDragThreshold_screen = 5.0;
// Points of a drawing closer than this (screen px) add nothing but noise.
constexpr double kMinDrawStep_screen = 2.0;
// One wheel notch (120 units) zooms by this factor.
constexpr double kZoomPerNotch = 1.25;

const QColor kBackground(14, 16, 19);
const QColor kDrawingColor(255, 196, 0);

}  // namespace

VideoView::VideoView(QWidget* parent) : QWidget(parent) {
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(320, 240);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setToolTip(
        tr("Left-click a robot to select it · right-click to set a target · "
           "right-drag to draw a path\nWheel: zoom · middle-drag: pan · "
           "double-click: fit · Esc: cancel drawing · Delete: clear goal"));
}

void VideoView::show(std::shared_ptr<const pipeline::LoopSnapshot> snapshot, OverlayScene scene) {
    const QSize old_size = imageSize();
    snapshot_ = std::move(snapshot);
    scene_ = std::move(scene);
    image_ = (snapshot_ && snapshot_->frame) ? wrapMat(snapshot_->frame->image) : QImage{};
    if (imageSize() != old_size && (follow_fit_ || old_size.isEmpty())) {
        fitToWindow();
    }
    update();
}

QSize VideoView::imageSize() const {
    return image_.isNull() ? QSize{} : image_.size();
}

void VideoView::setHintVisible(bool visible) {
    hint_visible_ = visible;
    update();
}

void VideoView::setPlaceholder(const QString& text) {
    if (text == placeholder_)
        return;
    placeholder_ = text;
    if (image_.isNull())
        update();
}

void VideoView::setTopInset(int inset_px) {
    if (inset_px == top_inset_px_)
        return;
    top_inset_px_ = inset_px;
    update();
}

void VideoView::setLegendVisible(bool visible) {
    legend_visible_ = visible;
    update();
}

void VideoView::fitToWindow() {
    follow_fit_ = true;
    transform_.fit(imageSize(), size());
    update();
}

void VideoView::cancelDrawing() {
    drawing_ = false;
    right_down_ = false;
    drawing_px_.clear();
    update();
}

void VideoView::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.fillRect(rect(), kBackground);
    if (!image_.isNull()) {
        // Zoomed out: smooth so the noise does not alias; zoomed in: show the real pixels.
        p.setRenderHint(QPainter::SmoothPixmapTransform, transform_.scale() < 1.0);
        p.drawImage(transform_.imageRectInWidget(image_.size()), image_);
        paintOverlayScene(p, scene_, visibility_, transform_,
                          rect().adjusted(0, top_inset_px_, 0, 0));
    } else {
        p.setPen(QColor(150, 155, 160));
        p.drawText(rect().adjusted(40, top_inset_px_, -40, 0), Qt::AlignCenter | Qt::TextWordWrap,
                   placeholder_);
    }
    paintDrawing(p);
    if (legend_visible_)
        paintLegend(p);
    if (hint_visible_) {
        paintHint(p);
    }
}

void VideoView::paintDrawing(QPainter& p) {
    if (drawing_px_.size() < 2) {
        return;
    }
    QPolygonF poly;
    for (const PixelVec& q : drawing_px_) {
        poly << transform_.toWidget(q);
    }
    p.setRenderHint(QPainter::Antialiasing, true);
    QPen pen(kDrawingColor, 2.0, Qt::DashLine, Qt::RoundCap, Qt::RoundJoin);
    p.setPen(pen);
    p.drawPolyline(poly);
}

void VideoView::paintLegend(QPainter& p) {
    // The colours are the overlay builder's own, so the legend cannot disagree with the picture.
    const pipeline::OverlayStyle style;
    struct Entry {
        OverlayColor color;
        QString text;
    };
    const Entry entries[] = {
        {style.detection, tr("detected particle")},
        {style.selection, tr("selected robot, its search region")},
        {style.trail, tr("robot's trail (5 s)")},
        {style.velocity, tr("velocity (where it is in 2 s)")},
        {style.field, tr("magnetic field direction")},
        {style.target, tr("target (small: point steered to)")},
        {style.path, tr("path and its nodes")},
        {style.planned_path, tr("planned detour")},
        {style.obstacle, tr("obstacle the planner avoids")},
        {kSimulatedRobotTagColor, tr("the simulated robot (simulation only)")},
    };
    QFont font = p.font();
    font.setPixelSize(12);
    p.setFont(font);
    const QFontMetrics fm(font);
    int text_w = 0;
    for (const Entry& e : entries)
        text_w = std::max(text_w, fm.horizontalAdvance(e.text));
    const int row_h = fm.height() + 3;
    const int count = static_cast<int>(std::size(entries));
    const QRect box(width() - text_w - 44, height() - count * row_h - 24, text_w + 34,
                    count * row_h + 14);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(20, 24, 30, 215));
    p.drawRoundedRect(box, 5, 5);
    for (int i = 0; i < count; ++i) {
        const QColor c(entries[i].color.r, entries[i].color.g, entries[i].color.b);
        const int y = box.top() + 7 + i * row_h;
        p.setPen(QPen(c, 3.0));
        p.drawLine(box.left() + 8, y + row_h / 2, box.left() + 22, y + row_h / 2);
        p.setPen(QColor(230, 232, 235));
        p.drawText(QRect(box.left() + 28, y, text_w + 4, row_h), Qt::AlignVCenter, entries[i].text);
    }
}

void VideoView::paintHint(QPainter& p) {
    const QString text =
        tr("Left-click a robot to select it   ·   Right-click to set a target"
           "   ·   Right-drag to draw a path   ·   Space: STOP");
    QFont font = p.font();
    font.setPixelSize(14);
    p.setFont(font);
    const QFontMetrics fm(font);
    const int w = fm.horizontalAdvance(text) + 28;
    const int h = fm.height() + 16;
    const QRect box((width() - w) / 2, height() - h - 40, w, h);
    p.setRenderHint(QPainter::Antialiasing, true);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(20, 24, 30, 215));
    p.drawRoundedRect(box, 6, 6);
    p.setPen(QColor(230, 232, 235));
    p.drawText(box, Qt::AlignCenter, text);
}

void VideoView::resizeEvent(QResizeEvent*) {
    if (follow_fit_) {
        transform_.fit(imageSize(), size());
    }
}

void VideoView::clickSelect(QPointF widget_point) {
    if (!snapshot_) {
        return;
    }
    const PixelVec at = transform_.toImage(widget_point);
    // The radius is in image pixels but a click is aimed on screen: when zoomed far out, a
    // few screen pixels of aim must still reach the robot.
    const double radius_px = std::max(select_radius_px_, 6.0 / transform_.scale());
    double best = std::numeric_limits<double>::infinity();
    const ParticleRecord* nearest = nullptr;
    for (const ParticleRecord& r : snapshot_->particles) {
        const double d = std::hypot(r.x_px - at.x, r.y_px - at.y);
        if (d < best) {
            best = d;
            nearest = &r;
        }
    }
    if (nearest != nullptr && best <= radius_px) {
        emit robotSelected(PixelVec{nearest->x_px, nearest->y_px}, nearest->particle);
    } else {
        emit selectionCleared();
    }
}

PixelVec VideoView::toImageInside(QPointF widget_point) const {
    const PixelVec at = transform_.toImage(widget_point);
    const QSize size = imageSize();
    if (size.isEmpty())
        return at;
    // A stroke that runs past the picture's edge follows the edge: the part drawn outside
    // was meant as "to the edge", and a goal outside the image would be refused.
    return PixelVec{std::clamp(at.x, 0.0, size.width() - 1.0),
                    std::clamp(at.y, 0.0, size.height() - 1.0)};
}

void VideoView::mousePressEvent(QMouseEvent* event) {
    setFocus();
    const QPointF pos = event->position();
    if (event->button() == Qt::LeftButton) {
        if (hint_visible_) {
            setHintVisible(false);
        }
        emit userInteracted();
        clickSelect(pos);
    } else if (event->button() == Qt::RightButton) {
        right_down_ = true;
        drawing_ = false;
        right_press_point_ = pos;
        drawing_px_.assign(1, toImageInside(pos));
    } else if (event->button() == Qt::MiddleButton) {
        panning_ = true;
        last_pan_point_ = pos;
        setCursor(Qt::ClosedHandCursor);
    }
}

void VideoView::mouseMoveEvent(QMouseEvent* event) {
    const QPointF pos = event->position();
    if (panning_) {
        follow_fit_ = false;
        transform_.panBy(pos - last_pan_point_);
        last_pan_point_ = pos;
        update();
    }
    if (right_down_) {
        const QPointF from_press = pos - right_press_point_;
        if (!drawing_ && std::hypot(from_press.x(), from_press.y()) >= kDragThreshold_screen) {
            drawing_ = true;
        }
        if (drawing_) {
            const QPointF last = transform_.toWidget(drawing_px_.back());
            if (std::hypot(pos.x() - last.x(), pos.y() - last.y()) >= kMinDrawStep_screen) {
                drawing_px_.push_back(toImageInside(pos));
                update();
            }
        }
    }
    if (!imageSize().isEmpty()) {
        const PixelVec at = transform_.toImage(pos);
        const bool inside = at.x >= -0.5 && at.y >= -0.5 && at.x < imageSize().width() - 0.5 &&
                            at.y < imageSize().height() - 0.5;
        emit cursorMoved(inside ? std::optional<PixelVec>(at) : std::nullopt);
    }
}

void VideoView::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::MiddleButton && panning_) {
        panning_ = false;
        unsetCursor();
    } else if (event->button() == Qt::RightButton && right_down_) {
        right_down_ = false;
        if (hint_visible_) {
            setHintVisible(false);
        }
        emit userInteracted();
        if (drawing_) {
            drawing_px_.push_back(toImageInside(event->position()));
            std::vector<PixelVec> path = std::move(drawing_px_);
            drawing_ = false;
            drawing_px_.clear();
            update();
            emit pathDrawn(std::move(path));
        } else {
            drawing_px_.clear();
            emit targetRequested(toImageInside(event->position()));
        }
    }
}

void VideoView::mouseDoubleClickEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton) {
        fitToWindow();
    }
}

void VideoView::wheelEvent(QWheelEvent* event) {
    const double notches = event->angleDelta().y() / 120.0;
    if (notches == 0.0 || imageSize().isEmpty()) {
        return;
    }
    follow_fit_ = false;
    transform_.zoomAbout(event->position(), std::pow(kZoomPerNotch, notches));
    update();
    event->accept();
}

void VideoView::keyPressEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Escape && (drawing_ || right_down_)) {
        cancelDrawing();
        return;
    }
    if (event->key() == Qt::Key_Delete || event->key() == Qt::Key_Backspace) {
        emit goalClearRequested();
        return;
    }
    QWidget::keyPressEvent(event);
}

void VideoView::leaveEvent(QEvent*) {
    emit cursorMoved(std::nullopt);
}

}  // namespace microsteer::ui
