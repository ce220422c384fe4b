#pragma once
// A QImage that views a frame's pixels without copying them. The returned image borrows the
// cv::Mat's buffer: keep the FramePtr alive for as long as the QImage is painted.

#include <QImage>

#include <opencv2/core/mat.hpp>

namespace microsteer::ui {

// 8-bit grey -> Grayscale8, 16-bit grey -> Grayscale16, BGR -> BGR888, BGRA -> ARGB32
// (same byte order on little-endian). Anything else: a null image.
QImage wrapMat(const cv::Mat& image);

}  // namespace microsteer::ui
