#pragma once
// Commands from the GUI or the CLI to the loop. Posted from any thread into a bounded
// lock-free queue that the loop drains once per frame before it tracks (ClosedLoop::post;
// a full queue refuses the command). Emergency stop is not a command: it acts at once, from
// the calling thread (ClosedLoop::emergencyStop).

#include <limits>
#include <memory>
#include <variant>
#include <vector>

#include "microsteer/control/ControllerSettings.h"
#include "microsteer/core/Vec2.h"
#include "microsteer/pipeline/FieldModeSettings.h"
#include "microsteer/pipeline/FieldScript.h"
#include "microsteer/pipeline/FrameCalibration.h"
#include "microsteer/pipeline/PipelineSettings.h"
#include "microsteer/vision/DetectorSettings.h"

namespace microsteer::pipeline {

// Select the detection nearest to a point, within a radius (infinity: however far).
struct SelectRobotAt {
    PixelVec point_px{};
    double radius_px{std::numeric_limits<double>::infinity()};
};
struct ClearSelection {};
struct SetTarget {
    LabVec_um target_um{};
};
// A path as drawn (the controller resamples it to the node spacing and smooths it).
struct SetPath {
    std::vector<LabVec_um> path_um;
};
struct ClearGoal {};
// Arming is always explicit; after a fault it is the only way back. The loop asks the coils
// and steers on with the field off ("arming…") until they confirm (LoopCore::watchArming).
struct Arm {};
struct Disarm {};
struct UpdateControllerSettings {
    control::ControllerSettings settings;
};
struct UpdateDetectorSettings {
    vision::DetectorSettings settings;
};
// Everything about tracking at once: the detector and the selected robot's search region.
struct UpdateTrackingSettings {
    TrackingSettings settings;
};

// calibrate-frame (pipeline/FrameCalibration.h) with the selected robot; needs the coils
// armed. While it runs the field follows the calibration, not the controller.
struct CalibrateFrame {
    FrameCalibrationSettings settings;
};
struct CancelFrameCalibration {};
// A new camera-to-coil frame (coils.camera_rotation_deg, camera_mirror), e.g. the one
// calibrate-frame found; the controller starts its offset estimate afresh.
struct SetCameraToCoilFrame {
    double rotation_deg{0.0};
    bool mirror{false};
};

// A field mode and its parameters (the manual direction as the user turns it, a new rolling
// frequency...). Scripted mode plays `script`, read from its file before it is posted: the
// loop never reads a file. Changing only parameters keeps the rotating field's phase.
struct SetFieldMode {
    FieldModeSettings settings;
    std::shared_ptr<const FieldScript> script{};
};

using LoopCommand =
    std::variant<SelectRobotAt, ClearSelection, SetTarget, SetPath, ClearGoal, Arm, Disarm,
                 UpdateControllerSettings, UpdateDetectorSettings, UpdateTrackingSettings,
                 CalibrateFrame, CancelFrameCalibration, SetCameraToCoilFrame, SetFieldMode>;

}  // namespace microsteer::pipeline
