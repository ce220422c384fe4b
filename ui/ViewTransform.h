#pragma once
// Maps between widget coordinates (logical pixels, origin top-left of the view) and image
// pixels (PixelVec: origin at the centre of pixel (0,0)). A uniform scale and an offset, so
// zoom and pan are exact and testable without painting.

#include <QPointF>
#include <QRectF>
#include <QSize>

#include "microsteer/core/Vec2.h"

namespace microsteer::ui {

class ViewTransform {
  public:
    // Scale the whole image into the widget, centred (letterboxed).
    void fit(QSize image_px, QSize widget);
    // Multiply the scale by `factor`, keeping the image point under `widget_point` fixed.
    void zoomAbout(QPointF widget_point, double factor);
    void panBy(QPointF widget_delta);

    QPointF toWidget(PixelVec image_px) const;
    PixelVec toImage(QPointF widget_point) const;
    // Where the image's pixel grid lands in the widget (corners of the outer pixels).
    QRectF imageRectInWidget(QSize image_px) const;

    double scale() const { return scale_; }  // widget px per image px
    QPointF offset() const { return offset_; }

    static constexpr double kMinScale = 0.02;
    static constexpr double kMaxScale = 64.0;

  private:
    double scale_{1.0};
    // Widget position of the top-left corner of image pixel (0,0).
    QPointF offset_{0.0, 0.0};
};

}  // namespace microsteer::ui
