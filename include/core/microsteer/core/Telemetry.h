#pragma once
// One row of telemetry per processed frame: what the loop saw, decided and commanded.
// A plain value type with no heap memory, so the loop can publish it every frame without
// allocating. The recorder writes it as CSV; the GUI plots it.

#include <cstdint>
#include <string_view>

#include "microsteer/core/Clock.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/Vec2.h"

namespace microsteer {

// Why the field is off in this frame (None when it is on).
enum class FieldOffReason : std::uint8_t {
    None = 0,
    NotArmed,
    NoSelection,
    NoGoal,
    TrackCoasting,  // the robot was not found in this frame; held off until it is again
    TrackLost,
    CoilFault,
    EmergencyStop,
    GoalDone,         // path finished with "stop at the end"
    CameraStalled,    // no new frame within the frame watchdog's deadline; arm again to go on
    LoopFailed,       // something on the loop thread failed; the coils were zeroed first
    WrongHandedness,  // the robot turns against the field: run calibrate-frame, arm again
    ScriptEnded,      // scripted mode: the script reached its `end` action
    Arming,           // an Arm was requested; zeros until the coils confirm it
};

// The selected robot's tracking state in this frame.
enum class RobotTrackState : std::uint8_t { NoSelection = 1, Tracking, Coasting, Lost };

std::string_view toString(FieldOffReason reason);
std::string_view toString(RobotTrackState state);

struct TelemetrySample {
    std::uint64_t frame_sequence{0};
    double t_s{0.0};          // source time of the frame (simulated time for the simulator)
    SteadyTime frame_time{};  // capture time on the steady clock

    // The selected robot.
    RobotTrackState track_state{RobotTrackState::NoSelection};
    int robot_id{-1};
    PixelVec robot_px{};
    LabVec_um robot_um{};
    LabVec_um velocity_um_s{};

    // Control.
    std::string_view mode{};  // "paper" | "adaptive" (a static string)
    // The field mode (pipeline::FieldMode's name, a static string) and, while a rotating
    // field plays, its heading alpha and frequency (the lab firmware's parameters).
    std::string_view field_mode{};
    double rolling_alpha_rad{0.0};
    double rolling_frequency_Hz{0.0};
    // While a rotating field plays, who renders it: "device" (the amplifier, from one
    // SET_WAVEFORM, phase-continuously) or "host" (sampled once a frame); empty otherwise.
    std::string_view field_rendering{};
    std::string_view phase{};  // the controller's phase name (a static string)
    bool has_target{false};
    LabVec_um target_um{};  // the point currently steered to (target, node or aim point)
    int node_index{-1};
    int node_count{0};
    double distance_to_goal_um{0.0};
    double offset_estimate_rad{0.0};
    double offset_confidence{0.0};  // 0..1
    double heading_snr{0.0};
    int window_n{0};

    // Actuation.
    bool armed{false};
    bool field_on{false};
    FieldOffReason field_off_reason{FieldOffReason::NotArmed};
    FieldVector_mT field_commanded_mT{};  // lab frame, after limiting
    CoilCurrents_A currents_commanded_A{};
    CoilCurrents_A currents_measured_A{};

    // Timing: frame available to the loop -> coil command handed to the driver.
    double loop_latency_ms{0.0};

    // Simulated ground truth of the robot (has_truth only with the simulated microscope).
    bool has_truth{false};
    LabVec_um truth_robot_um{};
    double truth_heading_rad{0.0};
    double truth_offset_rad{0.0};
};

}  // namespace microsteer
