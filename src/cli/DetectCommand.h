#pragma once
// microsteer-cli detect, shared by both executables. The frames come from an opener: the full
// microsteer-cli reads every format OpenCV reads and microsteer recordings
// (DetectInputAnyFormat.cpp); the front end reads PNG and TIFF through libpng and libtiff
// (FrontDetectInput.cpp) and hands everything else to the full one.

#include <opencv2/core/mat.hpp>

#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "Commands.h"
#include "microsteer/vision/Detection.h"

namespace microsteer::cli {

// Where detect's frames come from.
class DetectFrames {
  public:
    virtual ~DetectFrames() = default;
    // The next frame and its time; false at the end. Throws std::runtime_error naming the
    // file on unreadable data.
    virtual bool next(cv::Mat& image, double& time_s) = 0;
    // Detections that are not objects (the edges of an annotated recording's masked HUD).
    virtual void dropMasked(std::vector<vision::Detection>& detections, double radius_px) const {
        (void)detections;
        (void)radius_px;
    }
};

// Opens INPUT and MORE, writing to `out` what it chose; nullptr when this executable cannot
// read them (the front end then runs the full microsteer-cli instead).
using DetectFramesOpener = std::function<std::unique_ptr<DetectFrames>(
    const std::vector<std::string>& inputs, std::ostream& out)>;

// Thrown by detectWith() when the opener declined, before anything was written.
class NeedsFullCli : public std::runtime_error {
  public:
    NeedsFullCli() : std::runtime_error("the full microsteer-cli reads this input") {}
};

int detectWith(const CommandArgs& args, std::ostream& out, std::ostream& err,
               const DetectFramesOpener& open);

}  // namespace microsteer::cli
