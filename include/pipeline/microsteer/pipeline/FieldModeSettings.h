#pragma once
// What the loop does with the coils: steer a robot in closed loop (orienting, today's default,
// or rolling), or apply a field it is told (manual, an open-loop rotating field, a script).
// docs/control.md, "Field modes".

#include <optional>
#include <string>
#include <string_view>

#include "microsteer/core/Result.h"

namespace microsteer::pipeline {

enum class FieldMode {
    ClosedLoop = 1,     // the controller orients the robot's moment (the paper's way)
    Manual,             // a field of a direction and magnitude the user sets
    Rolling,            // an open-loop rotating field (RotatingFieldWaveform)
    ClosedLoopRolling,  // the controller chooses the rolling heading (alpha) to reach the goal
    Scripted,           // a timed sequence of field actions (FieldScript)
};

// "closed-loop", "manual", "rolling", "closed-loop-rolling", "scripted".
const char* toString(FieldMode mode);
std::optional<FieldMode> parseFieldMode(std::string_view text);
// The list above, for messages: "closed-loop, manual, rolling, closed-loop-rolling, scripted".
const char* fieldModeNames();

// True for the modes that need a selected robot and a goal.
constexpr bool steersARobot(FieldMode mode) {
    return mode == FieldMode::ClosedLoop || mode == FieldMode::ClosedLoopRolling;
}

struct FieldModeSettings {
    FieldMode mode{FieldMode::ClosedLoop};

    // --- manual: the field the user sets (lab frame; still through the coil limits) ---
    double manual_direction_deg{0.0};  // in the plane, counter-clockwise from +x
    double manual_magnitude_mT{1.0};
    double manual_z_mT{0.0};

    // --- rolling and closed-loop rolling (the lab firmware's parameters) ---
    // 2 mT at 1.5 Hz keeps every coil within the default 20 A/s slew (2π f A = 19 A/s with
    // the ideal pairs) and below the simulated bead's step-out (k|B|/2π = 1.9 Hz).
    double rolling_amplitude_mT{2.0};
    double rolling_frequency_Hz{1.5};
    double rolling_alpha_deg{90.0};  // open-loop only: closed-loop rolling chooses alpha
    double rolling_gamma_deg{90.0};
    double rolling_psi_deg{90.0};
    double rolling_turn_rate_deg_s{180.0};  // how fast alpha, gamma and psi may change
    double rolling_amplitude_rate_mT_s{20.0};

    // --- scripted: the script file (CSV or JSON, FieldScript.h) ---
    std::string script_file{};
};

// The loop renders the field once per frame, so a rotating field must turn less than half a
// revolution between two frames; the error names the frequency and the frame rate.
Result<void> checkFrequencyForFrameRate(const FieldModeSettings& s, double frames_per_s);

}  // namespace microsteer::pipeline
