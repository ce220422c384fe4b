#include "FrameReader.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <optional>
#include <stdexcept>
#include <utility>

#include "ImageInputs.h"

namespace microsteer::cli {

namespace {

std::vector<cv::Mat> readWithOpenCv(const std::string& path) {
    std::vector<cv::Mat> pages;
    if (!cv::imreadmulti(path, pages, cv::IMREAD_UNCHANGED) || pages.empty())
        throw std::runtime_error("cannot read image '" + path + "'");
    return pages;
}

}  // namespace

FrameReader::FrameReader(const std::vector<std::string>& inputs) {
    const auto opencv_reads = [](const std::string& path) { return cv::haveImageReader(path); };
    if (std::optional<std::vector<std::string>> files = imageFilesNamedBy(inputs, opencv_reads)) {
        images_.emplace(std::move(*files), &readWithOpenCv);
        return;
    }
    video_ = std::make_unique<cv::VideoCapture>(inputs[0]);
    if (!video_->isOpened()) {
        throw std::runtime_error("cannot open '" + inputs[0] +
                                 "' as a video or an image; check the path and format");
    }
    fps_ = video_->get(cv::CAP_PROP_FPS);
}

FrameReader::~FrameReader() = default;
FrameReader::FrameReader(FrameReader&&) noexcept = default;
FrameReader& FrameReader::operator=(FrameReader&&) noexcept = default;

bool FrameReader::next(cv::Mat& image, double& time_s) {
    if (images_)
        return images_->next(image, time_s);
    if (!video_->read(image) || image.empty())
        return false;
    time_s = fps_ > 0 ? static_cast<double>(index_) / fps_ : static_cast<double>(index_);
    ++index_;
    return true;
}

}  // namespace microsteer::cli
