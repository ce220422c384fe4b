#include "microsteer/record/Snapshot.h"

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <vector>

namespace microsteer::record {

Result<void> saveSnapshotPng(const cv::Mat& annotated, const std::filesystem::path& path) {
    if (annotated.empty()) {
        return makeError(ErrorCategory::InvalidArgument,
                         "snapshot " + path.string() + ": there is no frame to save yet");
    }
    std::vector<uchar> png;
    try {
        if (!cv::imencode(".png", annotated, png)) {
            return makeError(
                ErrorCategory::Fatal,
                "snapshot " + path.string() + ": PNG encoding failed (unsupported image type)");
        }
    } catch (const cv::Exception& e) {
        return makeError(ErrorCategory::InvalidArgument,
                         "snapshot " + path.string() + ": cannot encode as PNG: " + e.what());
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) {
        return makeError(ErrorCategory::Fatal,
                         "cannot create snapshot " + path.string() +
                             ": check that the folder exists and is writable");
    }
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    out.flush();
    if (!out) {
        return makeError(ErrorCategory::Fatal,
                         "writing snapshot " + path.string() + " failed: is the disk full?");
    }
    return {};
}

}  // namespace microsteer::record
