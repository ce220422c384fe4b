#pragma once
// One frame after another from a video file, a printf-style image pattern, a folder of images
// or a list of image files (microsteer-cli detect's INPUT), in any format OpenCV reads; a
// multi-page TIFF gives one frame per page.

#include <opencv2/core/mat.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ImageSequenceReader.h"

namespace cv {
class VideoCapture;
}

namespace microsteer::cli {

class FrameReader {
  public:
    // Throws std::runtime_error naming the input when nothing can be read from it.
    explicit FrameReader(const std::vector<std::string>& inputs);
    ~FrameReader();
    FrameReader(FrameReader&&) noexcept;
    FrameReader& operator=(FrameReader&&) noexcept;

    // The next frame and its time (the video's, else the index); false at the end.
    bool next(cv::Mat& image, double& time_s);

  private:
    std::optional<ImageSequenceReader> images_;
    std::unique_ptr<cv::VideoCapture> video_;
    double fps_{0.0};
    std::size_t index_{0};
};

}  // namespace microsteer::cli
