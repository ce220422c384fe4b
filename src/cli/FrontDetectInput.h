#pragma once
// detect's input in microsteer-cli's front end: image files, a folder or a pattern of PNG and
// TIFF files that PngTiffReader reads exactly as OpenCV would. Anything else (a video, a
// recording, JPEG, a palette PNG, ...) it declines, and the full microsteer-cli reads it.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "DetectCommand.h"

namespace microsteer::cli {

// nullptr when the inputs are not all readable here (DetectFramesOpener's contract).
std::unique_ptr<DetectFrames> openPngTiffFrames(const std::vector<std::string>& inputs,
                                                std::ostream& out);

}  // namespace microsteer::cli
