#pragma once
// A compass for the manual field's direction: the arrow points where the field points in the
// lab frame (x right, y up, as the image shows it), the mouse sets it (press or drag), the
// arrow keys turn it (Left counter-clockwise, Right clockwise; 5° a press, 1° with Shift).

#include <QWidget>

namespace microsteer::ui {

class CompassWidget : public QWidget {
    Q_OBJECT
  public:
    explicit CompassWidget(QWidget* parent = nullptr);

    // Degrees counter-clockwise from +x, in (-180, 180].
    double direction_deg() const { return direction_deg_; }
    // Shows a direction without emitting directionChanged (settings from elsewhere).
    void setDirection(double direction_deg);

    QSize sizeHint() const override { return {140, 140}; }
    QSize minimumSizeHint() const override { return {90, 90}; }

  signals:
    void directionChanged(double direction_deg);

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

  private:
    void pointAt(QPointF position);
    void turnTo(double direction_deg);

    double direction_deg_{0.0};
};

}  // namespace microsteer::ui
