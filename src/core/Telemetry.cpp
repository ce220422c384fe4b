#include "microsteer/core/Telemetry.h"

namespace microsteer {

std::string_view toString(FieldOffReason reason) {
    switch (reason) {
        case FieldOffReason::None:
            return "on";
        case FieldOffReason::NotArmed:
            return "not armed";
        case FieldOffReason::NoSelection:
            return "no robot selected";
        case FieldOffReason::NoGoal:
            return "no target or path";
        case FieldOffReason::TrackCoasting:
            return "robot not found in this frame";
        case FieldOffReason::TrackLost:
            return "robot lost";
        case FieldOffReason::CoilFault:
            return "coil fault";
        case FieldOffReason::EmergencyStop:
            return "emergency stop";
        case FieldOffReason::GoalDone:
            return "path finished";
        case FieldOffReason::CameraStalled:
            return "camera stalled";
        case FieldOffReason::LoopFailed:
            return "loop failed";
        case FieldOffReason::WrongHandedness:
            return "wrong handedness";
        case FieldOffReason::ScriptEnded:
            return "script ended";
        case FieldOffReason::Arming:
            return "arming…";
    }
    return "unknown";
}

std::string_view toString(RobotTrackState state) {
    switch (state) {
        case RobotTrackState::NoSelection:
            return "no selection";
        case RobotTrackState::Tracking:
            return "tracking";
        case RobotTrackState::Coasting:
            return "coasting";
        case RobotTrackState::Lost:
            return "lost";
    }
    return "unknown";
}

}  // namespace microsteer
