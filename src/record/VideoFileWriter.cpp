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
            return "Motion-JPEG in AVI (OpenCV's writer)";
        case VideoFormat::Ffv1Mkv:
            return "FFV1 (FFmpeg encoder ffv1) in Matroska";
        case VideoFormat::H264Mp4:
            return "H.264 (FFmpeg encoder libx264) in MP4";
    }
    return "unknown";
}

// Motion-JPEG goes through OpenCV's own AVI writer: it hands each frame to the OS within a
// frame or two, while FFmpeg's AVI muxer holds 256 KiB in its buffer (seconds of small
// frames), which a kill -9 loses (measured; docs/recording.md).
int backend(VideoFormat format) {
    return format == VideoFormat::MjpegAvi ? cv::CAP_OPENCV_MJPEG : cv::CAP_FFMPEG;
}

}  // namespace

Result<VideoFileWriter> VideoFileWriter::open(const std::filesystem::path& path, VideoFormat format,
                                              double fps, cv::Size size, bool colour,
                                              int mjpeg_quality) {
    VideoFileWriter w;
    w.path_ = path;
    w.size_ = size;
    w.colour_ = colour;
    try {
        w.writer_.open(path.string(), backend(format), fourcc(format), fps, size, colour);
        if (w.writer_.isOpened() && format == VideoFormat::MjpegAvi) {
            w.writer_.set(cv::VIDEOWRITER_PROP_QUALITY, mjpeg_quality);
        }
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
            ok = w.open(probe.string(), backend(format), fourcc(format), 30.0, cv::Size(64, 64),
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
