#include "microsteer/record/RecordingSettings.h"

#include <string>

namespace microsteer::record {

std::string_view toString(VideoFormat format) {
    switch (format) {
        case VideoFormat::MjpegAvi:
            return "mjpeg";
        case VideoFormat::Ffv1Mkv:
            return "ffv1";
        case VideoFormat::H264Mp4:
            return "h264";
    }
    return "unknown";
}

Result<VideoFormat> parseVideoFormat(std::string_view text) {
    if (text == "mjpeg" || text == "avi")
        return VideoFormat::MjpegAvi;
    if (text == "ffv1" || text == "mkv")
        return VideoFormat::Ffv1Mkv;
    if (text == "h264" || text == "mp4")
        return VideoFormat::H264Mp4;
    return makeError(ErrorCategory::InvalidArgument,
                     "unknown video format '" + std::string(text) +
                         "': use mjpeg (AVI, default), ffv1 (MKV) or h264 (MP4)");
}

std::string_view fileExtension(VideoFormat format) {
    switch (format) {
        case VideoFormat::MjpegAvi:
            return ".avi";
        case VideoFormat::Ffv1Mkv:
            return ".mkv";
        case VideoFormat::H264Mp4:
            return ".mp4";
    }
    return ".avi";
}

}  // namespace microsteer::record
