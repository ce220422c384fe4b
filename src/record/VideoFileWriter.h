#pragma once
// One video file of a recording: Motion-JPEG through OpenCV's AVI writer, FFV1 and H.264
// through OpenCV's FFmpeg back end.

#include <opencv2/videoio.hpp>

#include <filesystem>

#include "microsteer/core/Result.h"
#include "microsteer/record/RecordingSettings.h"

namespace microsteer::record {

class VideoFileWriter {
  public:
    // Opens the file for frames of `size`; `colour` false writes 8-bit grey frames.
    static Result<VideoFileWriter> open(const std::filesystem::path& path, VideoFormat format,
                                        double fps, cv::Size size, bool colour, int mjpeg_quality);
    // Fails with an Error naming the encoder when this OpenCV/FFmpeg cannot write `format`.
    static Result<void> checkEncoder(VideoFormat format, const std::filesystem::path& folder);

    VideoFileWriter(VideoFileWriter&&) = default;
    VideoFileWriter& operator=(VideoFileWriter&&) = default;
    ~VideoFileWriter() { close(); }

    // `image` must be 8-bit, of the opened size, BGR when colour else grey.
    void write(const cv::Mat& image) { writer_.write(image); }
    void close() { writer_.release(); }
    const std::filesystem::path& path() const { return path_; }
    cv::Size size() const { return size_; }
    bool colour() const { return colour_; }

  private:
    VideoFileWriter() = default;
    std::filesystem::path path_;
    cv::VideoWriter writer_;
    cv::Size size_{};
    bool colour_{true};
};

}  // namespace microsteer::record
