#pragma once
// The fault that turned the field off and keeps it off until an explicit Arm: a coil fault
// (the amplifier's flags, a lost or silent link, a refused or failed command), a stalled
// camera, or a failure on the loop thread. Latched by LoopCore, cleared by Arm; the CLI ends a
// run on it and reports it (exit status 3), the window shows it.

#include <cstdint>
#include <string>

#include "microsteer/core/Clock.h"
#include "microsteer/core/Telemetry.h"

namespace microsteer::pipeline {

struct LoopFault {
    // reason: also WrongHandedness (the live handedness check, control/HandednessCheck.h).
    FieldOffReason reason{FieldOffReason::CoilFault};  // CoilFault | CameraStalled | LoopFailed
    std::string message;                               // for people: what, and what to do
    SteadyTime at{};                                   // when the loop noticed it
    std::uint32_t coil_fault_flags{0};                 // coils::CoilFault bits at that moment
    bool after_a_frame{false};                         // false: before the first frame
    std::uint64_t last_frame_sequence{0};              // the newest frame the loop had seen
};

}  // namespace microsteer::pipeline
