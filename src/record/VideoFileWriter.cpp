#include "VideoFileWriter.h"

#include <opencv2/core.hpp>

#include <string>
#include <system_error>

namespace microsteer::record {

namespace {

int fourcc(VideoFormat format) {
    switch (format) {
        case VideoFormat::MjpegAvi:
            return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
        case VideoFormat::Ffv1Mkv:
            return cv::VideoWriter::fourcc('F', 'F', 'V', '1');
        case VideoFormat::H264Mp4:
            return cv::VideoWriter::fourcc('a', 'v', 'c', '1');
    }
    return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
}

const char* encoderName(VideoFormat format) {
    switch (format) {
        case VideoFormat::MjpegAvi:
            return "Motion-JPEG (FFmpeg encoder mjpeg) in AVI";
        case VideoFormat::Ffv1Mkv:
            return "FFV1 (FFmpeg encoder ffv1) in Matroska";
        case VideoFormat::H264Mp4:
            return "H.264 (FFmpeg encoder libx264) in MP4";
    }
    return "unknown";
}

}  // namespace

Result<VideoFileWriter> VideoFileWriter::open(const std::filesystem::path& path, VideoFormat format,
                                              double fps, cv::Size size, bool colour) {
    VideoFileWriter w;
    w.path_ = path;
    w.size_ = size;
    w.colour_ = colour;
    try {
        w.writer_.open(path.string(), cv::CAP_FFMPEG, fourcc(format), fps, size, colour);
    } catch (const cv::Exception& e) {
        return makeError(ErrorCategory::Fatal, std::string("cannot open video ") + path.string() +
                                                   " for " + encoderName(format) + ": " + e.what());
    }
    if (!w.writer_.isOpened()) {
        return makeError(ErrorCategory::Fatal,
                         "cannot open video " + path.string() + " for " + encoderName(format) +
                             " (" + std::to_string(size.width) + "x" + std::to_string(size.height) +
                             "): the folder is not writable or OpenCV's FFmpeg lacks the encoder");
    }
    return w;
}

Result<void> VideoFileWriter::checkEncoder(VideoFormat format,
                                           const std::filesystem::path& folder) {
    const std::filesystem::path probe =
        folder / (".microsteer-encoder-check" + std::string(fileExtension(format)));
    bool ok = false;
    {
        cv::VideoWriter w;
        try {
            ok = w.open(probe.string(), cv::CAP_FFMPEG, fourcc(format), 30.0, cv::Size(64, 64),
                        true);
            if (ok)
                w.write(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 0, 0)));
        } catch (const cv::Exception&) {
            ok = false;
        }
    }
    std::error_code ec;
    std::filesystem::remove(probe, ec);
    if (!ok) {
        return makeError(ErrorCategory::InvalidArgument,
                         std::string("this OpenCV/FFmpeg cannot write ") + encoderName(format) +
                             ": install the encoder or choose --format mjpeg");
    }
    return {};
}

}  // namespace microsteer::record
