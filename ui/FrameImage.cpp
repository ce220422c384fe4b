#include "FrameImage.h"

namespace microsteer::ui {

QImage wrapMat(const cv::Mat& image) {
    if (image.empty() || image.dims != 2) {
        return {};
    }
    QImage::Format format = QImage::Format_Invalid;
    switch (image.type()) {
        case CV_8UC1:
            format = QImage::Format_Grayscale8;
            break;
        case CV_16UC1:
            format = QImage::Format_Grayscale16;
            break;
        case CV_8UC3:
            format = QImage::Format_BGR888;
            break;
        case CV_8UC4:
            format = QImage::Format_ARGB32;
            break;
        default:
            return {};
    }
    // The const-data constructor never writes to the buffer (a write would detach a copy).
    return QImage(static_cast<const uchar*>(image.data), image.cols, image.rows,
                  static_cast<qsizetype>(image.step[0]), format);
}

}  // namespace microsteer::ui
