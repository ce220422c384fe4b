#pragma once
// Which image files a list of INPUTs names, shared by both halves of microsteer-cli (the
// front end's PNG/TIFF path and the full reader): several files as given, the images of a
// folder in name order, or the frames of a printf-style pattern.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace microsteer::cli {

// The files, or nothing when INPUT is one file that `is_image_file` does not take for an image
// (a video, then). Throws std::runtime_error naming the input when a folder holds no images or
// a pattern matches no file.
std::optional<std::vector<std::string>> imageFilesNamedBy(
    const std::vector<std::string>& inputs,
    const std::function<bool(const std::string&)>& is_image_file);

}  // namespace microsteer::cli
