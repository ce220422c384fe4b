#pragma once
// calibrate-frame's procedure, one frame at a time on the loop thread: with the selected robot,
// the field points in a few headings (coil axes) in turn; each is held `settle_s` for the
// robot to turn onto it, then `measure_s` while the robot's positions are collected. A
// straight-line fit of position against time gives the direction it moved in the image; the
// headings and directions go to coils::fitCameraToCoilFrame. Opposite headings follow each
// other, so the robot comes back near where it started.
//
// LoopCore owns one while a calibration runs (LoopCommand CalibrateFrame): it asks for the
// field to apply each frame and keeps every safety rule of the loop (armed, robot tracked).

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "microsteer/coils/CameraFrameFit.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::pipeline {

struct FrameCalibrationSettings {
    int headings{8};        // 3..36, spread evenly round the circle
    double settle_s{1.5};   // the robot turns onto a new heading
    double measure_s{2.5};  // its motion is measured (16-20 um at 8 um/s)
    double field_magnitude_mT{1.0};
    double min_displacement_um{3.0};  // less motion than this in a measurement: a failure
    coils::FrameFitLimits limits{};
};

// What a caller (CLI, GUI) sees of a calibration: under way, or finished with a fit or a
// failure. Copied into every snapshot.
struct FrameCalibrationStatus {
    bool running{false};
    int heading_index{0};  // the heading being applied (0-based)
    int headings{0};
    std::optional<coils::CameraFrameFit> fit;  // set once it finished well
    std::string failure;                       // set once it finished badly
    std::vector<coils::FrameSample> samples;   // the measured headings so far
};

class FrameCalibration {
  public:
    // Throws std::invalid_argument for settings out of range.
    explicit FrameCalibration(const FrameCalibrationSettings& settings);

    // One frame: the robot's position (lab frame) when it was found in this frame. Returns
    // the field to apply now, in coil axes (zero once finished).
    FieldVector_mT update(double time_s, std::optional<LabVec_um> robot_um);
    // Ends it with a failure (the robot was lost, the coils stopped, the user cancelled).
    void abort(const std::string& why);

    bool finished() const { return !status_.running; }
    const FrameCalibrationStatus& status() const { return status_; }
    // The field heading k of the sequence, coil axes.
    double heading_rad(int k) const;

  private:
    void finishHeading();
    void finishAll();

    FrameCalibrationSettings settings_;
    FrameCalibrationStatus status_;
    std::optional<double> heading_start_s_;
    std::vector<double> t_s_;
    std::vector<LabVec_um> p_um_;
};

// The least-squares velocity of positions against time (um/s); nullopt with fewer than three
// points or no spread in time.
std::optional<LabVec_um> fitVelocity_um_s(std::span<const double> t_s,
                                          std::span<const LabVec_um> p_um);

}  // namespace microsteer::pipeline
