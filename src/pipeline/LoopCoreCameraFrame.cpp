// LoopCore and the camera-to-coil frame: calibrate-frame (starting, stepping and ending a
// FrameCalibration), applying a new frame, and the live handedness check. Kept apart from
// LoopCore.cpp's steering so each reads on its own.

#include <cmath>
#include <sstream>

#include "microsteer/pipeline/LoopCore.h"

namespace microsteer::pipeline {

void LoopCore::startCalibration(const FrameCalibrationSettings& settings) {
    if (!robot_tracker_.hasSelection()) {
        setMessage("calibrate-frame needs a robot: click the robot to select it first");
        return;
    }
    try {
        calibration_.emplace(settings);
    } catch (const std::invalid_argument& e) {
        setMessage(e.what());
        return;
    }
    calibration_status_ = calibration_->status();
    setMessage("");
}

control::ControlOutput LoopCore::calibrationStep(double time_s, const vision::TrackUpdate& update) {
    const bool tracked = update.status == vision::TrackStatus::Tracking;
    const std::optional<LabVec_um> at =
        tracked ? std::optional<LabVec_um>(telemetry_.robot_um) : std::nullopt;
    // The calibration asks in coil axes; the commander turns lab into coil axes with the
    // frame configured now, so this asks for exactly that coil field whatever the frame.
    const FieldVector_mT coil_mT = calibration_->update(time_s, at);
    calibration_status_ = calibration_->status();
    control::ControlOutput out{};
    out.field_mT = field_commander_.frame().toLab(coil_mT);
    out.field_on = tracked && !calibration_->finished();
    telemetry_.phase = "calibrating frame";
    telemetry_.has_target = false;
    if (tracked)
        telemetry_.velocity_um_s = image_to_lab_.displacementToLab(update.velocity_px_s);
    if (calibration_->finished())
        endCalibration({});
    return out;
}

void LoopCore::endCalibration(const std::string& failure) {
    if (!calibration_)
        return;
    if (!failure.empty())
        calibration_->abort(failure);
    calibration_status_ = calibration_->status();
    calibration_.reset();
    // The field the controller's estimate was learnt under was the calibration's.
    controller_.reset();
    if (has_goal_)
        controller_.setGoal(goal_);
    if (!calibration_status_->failure.empty())
        setMessage("calibrate-frame failed: " + calibration_status_->failure);
}

void LoopCore::setCameraToCoilFrame(const SetCameraToCoilFrame& frame) {
    const double rotation_deg = frame.rotation_deg;
    const bool mirror = frame.mirror;
    try {
        field_commander_ = coils::FieldCommander(
            field_commander_.model(), field_commander_.limits(),
            coils::CameraToCoilFrame(rotation_deg, mirror), field_commander_.encoding());
    } catch (const std::invalid_argument& e) {
        setMessage(std::string("camera-to-coil frame refused: ") + e.what());
        return;
    }
    settings_.coils.camera_rotation_deg = rotation_deg;
    settings_.coils.camera_mirror = mirror;
    last_field_mT_ = {};
    handedness_.reset();
    controller_.reset();
    if (has_goal_)
        controller_.setGoal(goal_);
}

FieldOffReason LoopCore::watchHandedness(double time_s, bool tracked, FieldOffReason reason) {
    // Only where the commanded field is the heading the robot should take: a rotating field
    // (rolling, scripted) turns while the robot does not, and the user turns a manual field.
    if (!settings_.control.handedness_check || calibrating() ||
        field_modes_.mode() != FieldMode::ClosedLoop) {
        handedness_.reset();
        return reason;
    }
    if (reason != FieldOffReason::None) {
        // A frame without the robot holds the blocks; any other reason ends what was watched.
        if (reason != FieldOffReason::TrackCoasting)
            handedness_.reset();
        return reason;
    }
    if (!tracked)
        return reason;
    const FieldVector_mT& b = telemetry_.field_commanded_mT;
    handedness_.add(time_s, std::atan2(b.y, b.x), telemetry_.robot_um);
    if (!handedness_.tripped())
        return reason;
    disarmBecause(FieldOffReason::WrongHandedness);
    setMessage("Robot turns against the field (" + handedness_.describe() +
               "): the image is mirrored against the coils and the camera-to-coil frame does not "
               "say so (coils.camera_mirror); coils at zero. Run calibrate-frame (Loop > "
               "Calibrate camera-to-coil frame, or microsteer-cli calibrate-frame), then arm "
               "again");
    latchFault(FieldOffReason::WrongHandedness, message_, 0);
    handedness_.reset();
    return FieldOffReason::WrongHandedness;
}

}  // namespace microsteer::pipeline
