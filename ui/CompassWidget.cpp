#include "CompassWidget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <cmath>
#include <numbers>

namespace microsteer::ui {

namespace {

double wrapDeg(double deg) {
    double d = std::remainder(deg, 360.0);
    return d <= -180.0 ? d + 360.0 : d;
}

}  // namespace

CompassWidget::CompassWidget(QWidget* parent) : QWidget(parent) {
    setFocusPolicy(Qt::StrongFocus);
    setToolTip(
        tr("Field direction: click or drag to point it; Left/Right arrow keys turn it "
           "by 5° (1° with Shift)"));
    setAccessibleName(tr("Field direction"));
}

void CompassWidget::setDirection(double direction_deg) {
    direction_deg_ = wrapDeg(direction_deg);
    update();
}

void CompassWidget::turnTo(double direction_deg) {
    const double d = wrapDeg(direction_deg);
    if (d == direction_deg_)
        return;
    direction_deg_ = d;
    update();
    emit directionChanged(direction_deg_);
}

void CompassWidget::pointAt(QPointF position) {
    const QPointF centre = QRectF(rect()).center();
    const double dx = position.x() - centre.x();
    const double dy = centre.y() - position.y();  // the screen's y runs down, the lab's up
    if (std::hypot(dx, dy) < 3.0)
        return;  // the centre has no direction
    turnTo(std::atan2(dy, dx) * 180.0 / std::numbers::pi);
}

void CompassWidget::mousePressEvent(QMouseEvent* event) {
    setFocus(Qt::MouseFocusReason);
    pointAt(event->position());
}

void CompassWidget::mouseMoveEvent(QMouseEvent* event) {
    if (event->buttons() & Qt::LeftButton)
        pointAt(event->position());
}

void CompassWidget::keyPressEvent(QKeyEvent* event) {
    const double step = (event->modifiers() & Qt::ShiftModifier) ? 1.0 : 5.0;
    if (event->key() == Qt::Key_Left) {
        turnTo(direction_deg_ + step);
    } else if (event->key() == Qt::Key_Right) {
        turnTo(direction_deg_ - step);
    } else {
        QWidget::keyPressEvent(event);
    }
}

void CompassWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QRectF area = QRectF(rect()).adjusted(14, 14, -14, -14);
    const double side = std::min(area.width(), area.height());
    const QRectF dial(area.center().x() - side / 2, area.center().y() - side / 2, side, side);
    const QPointF centre = dial.center();
    const double radius = side / 2;

    p.setPen(QPen(palette().color(QPalette::Mid), 1.5));
    p.setBrush(palette().color(QPalette::Base));
    p.drawEllipse(dial);
    p.setPen(palette().color(QPalette::Text));
    p.drawText(QRectF(centre.x() + radius + 1, centre.y() - 8, 14, 16), Qt::AlignCenter, "x");
    p.drawText(QRectF(centre.x() - 7, centre.y() - radius - 15, 14, 14), Qt::AlignCenter, "y");
    for (int tick = 0; tick < 360; tick += 45) {
        const double a = tick * std::numbers::pi / 180.0;
        const QPointF dir(std::cos(a), -std::sin(a));
        p.drawLine(centre + dir * (radius - 6), centre + dir * radius);
    }

    const double a = direction_deg_ * std::numbers::pi / 180.0;
    const QPointF dir(std::cos(a), -std::sin(a));
    const QPointF normal(-dir.y(), dir.x());
    const QPointF tip = centre + dir * (radius - 4);
    const QColor arrow = hasFocus() ? palette().color(QPalette::Highlight) : QColor(200, 60, 40);
    p.setPen(QPen(arrow, 3, Qt::SolidLine, Qt::RoundCap));
    p.drawLine(centre, tip - dir * 8);
    QPainterPath head;
    head.moveTo(tip);
    head.lineTo(tip - dir * 12 + normal * 6);
    head.lineTo(tip - dir * 12 - normal * 6);
    head.closeSubpath();
    p.fillPath(head, arrow);
    p.setPen(palette().color(QPalette::Text));
    p.drawText(QRectF(dial.left(), dial.bottom() - 2, dial.width(), 14), Qt::AlignCenter,
               QString::number(direction_deg_, 'f', 0) + QString::fromUtf8("°"));
}

}  // namespace microsteer::ui
