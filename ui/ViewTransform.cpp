#include "ViewTransform.h"

#include <algorithm>

namespace microsteer::ui {

void ViewTransform::fit(QSize image_px, QSize widget) {
    if (image_px.isEmpty() || widget.isEmpty()) {
        return;
    }
    scale_ = std::min(static_cast<double>(widget.width()) / image_px.width(),
                      static_cast<double>(widget.height()) / image_px.height());
    offset_ = QPointF((widget.width() - scale_ * image_px.width()) / 2.0,
                      (widget.height() - scale_ * image_px.height()) / 2.0);
}

void ViewTransform::zoomAbout(QPointF widget_point, double factor) {
    const PixelVec anchor = toImage(widget_point);
    scale_ = std::clamp(scale_ * factor, kMinScale, kMaxScale);
    // Put the anchor back under the cursor at the new scale.
    offset_ = widget_point - QPointF((anchor.x + 0.5) * scale_, (anchor.y + 0.5) * scale_);
}

void ViewTransform::panBy(QPointF widget_delta) {
    offset_ += widget_delta;
}

QPointF ViewTransform::toWidget(PixelVec image_px) const {
    return offset_ + QPointF((image_px.x + 0.5) * scale_, (image_px.y + 0.5) * scale_);
}

PixelVec ViewTransform::toImage(QPointF widget_point) const {
    const QPointF d = widget_point - offset_;
    return {d.x() / scale_ - 0.5, d.y() / scale_ - 0.5};
}

QRectF ViewTransform::imageRectInWidget(QSize image_px) const {
    return {offset_, QSizeF(image_px.width() * scale_, image_px.height() * scale_)};
}

}  // namespace microsteer::ui
