#pragma once
// Frames from a list of image files, one per page (a multi-page TIFF gives one frame per page),
// each frame's time its index. The codec is the caller's: OpenCV's in the full microsteer-cli,
// libpng/libtiff in its front end (PngTiffReader.h).

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace microsteer::cli {

class ImageSequenceReader {
  public:
    // Every page of one file; throws std::runtime_error naming the file when it cannot.
    using PageReader = std::function<std::vector<cv::Mat>(const std::string& path)>;

    ImageSequenceReader(std::vector<std::string> files, PageReader read_pages);

    // The next frame and its index as its time; false after the last page of the last file.
    bool next(cv::Mat& image, double& time_s);

  private:
    std::vector<std::string> files_;
    PageReader read_pages_;
    std::size_t file_{0};
    std::vector<cv::Mat> pages_;  // of the current file
    std::size_t page_{0};
    std::size_t index_{0};
};

}  // namespace microsteer::cli
