#pragma once
// Whole closed-loop trials in the simulated world, through the real tracker (never ground
// truth), as fast as the CPU allows: the proof that a controller does what it claims.
// `microsteer-cli trials` prints the summary; docs/control.md describes the tasks.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "microsteer/control/ControllerSettings.h"
#include "microsteer/core/DeviceEventLog.h"
#include "microsteer/core/Vec2.h"
#include "microsteer/sim/MagneticModel.h"
#include "microsteer/sim/WorldPreset.h"

namespace microsteer::pipeline {

enum class TrialTask { Target = 1, Path };

struct TrialConfig {
    TrialTask task{TrialTask::Target};
    control::ControllerMode mode{control::ControllerMode::Adaptive};
    int trials{10};
    std::uint64_t seed{1};
    // The world.
    sim::WorldPreset world{sim::WorldPreset::Default};  // the picture: clean or realistic
    double speed_um_s{8.0};
    double offset_drift_deg_per_min{0.0};  // a steady drift of the hidden offset, this fast
    double offset_walk_deg_per_min{0.0};   // plus a random walk of this rms rate (simulation.md)
    double noise_scale{1.0};
    double fps{30.0};
    double latency_ms{0.0};  // actuation latency added by the simulated coils
    // How the field turns the robot (docs/simulation.md, "Magnetic models").
    sim::MagneticModelKind magnetic_model{sim::MagneticModelKind::Dipole};
    // Under the induced model the controller learns the offset modulo 180 deg
    // (control.axial_offset); false runs it as for a dipole, for comparison.
    bool axial_offset_when_induced{true};
    // The velocity window's noise model (control.velocity_noise_model).
    control::VelocityNoiseModel velocity_noise_model{control::VelocityNoiseModel::IndependentSteps};
    // The controller's in-plane field magnitude. Unset: 1 mT for the dipole, 2 mT for the
    // induced moment, whose torque goes as B^2: at 1 mT it turns at most 0.6 rad/s, a
    // turning circle of 13 um, too wide to come within arrival_um of a target.
    std::optional<double> field_mT;
    int distractors{6};
    int width_px{1280};
    int height_px{1024};
    double um_per_px{0.345};
    // The task.
    double distance_um{150.0};   // target task: start-to-target distance
    double path_span_um{150.0};  // path task: length of the S curve's axis
    double path_amplitude_um{25.0};
    double arrival_um{5.0};      // the robot has arrived when this close (ground truth)
    double timeout_factor{3.0};  // success means arrival within this times the straight-line time
    double hold_s{10.0};         // how long the hold is measured after arrival
    // The camera's mount against the coils (simulation.camera_rotation_deg, camera_mirror),
    // and whether calibrate-frame runs first in each trial (its frame is then applied).
    double camera_rotation_deg{0.0};
    bool camera_mirror{false};
    bool calibrate_frame{false};
    // Closed-loop rolling (`trials --mode rolling`): a fuel-free bead (no self-propulsion)
    // rolled by a rotating field whose heading the controller chooses, with the coil axes
    // turned against the camera by a random angle per trial (the offset it must learn). The
    // straight-line time is distance / the synchronous rolling speed ε a 2π f.
    bool rolling{false};
    double rolling_amplitude_mT{2.0};
    double rolling_frequency_Hz{1.5};
};

// The speed a bead of the simulated world rolls at below step-out: ε a 2π f.
double rollingSpeed_um_s(const TrialConfig& config);

struct TrialResult {
    int index{0};
    std::uint64_t seed{0};
    bool success{false};
    std::string failure;                     // why not, for people
    double straight_line_s{0.0};             // distance / v0 (path: path length / v0)
    double arrival_s{0.0};                   // time to target or path completion (when success)
    double time_ratio{0.0};                  // arrival_s / straight_line_s
    double hold_radius_um{0.0};              // median distance to the target while holding
    double path_rms_um{0.0};                 // RMS cross-track error while following (path task)
    double path_squared_error_sum_um2{0.0};  // for the pooled RMS over all trials
    int path_samples{0};
    double true_offset_deg{0.0};
    double final_offset_estimate_deg{0.0};
    double latency_ms_median{0.0};
    double latency_ms_p99{0.0};
    int frames{0};
    // A fault stopped the run (its reason, e.g. "wrong handedness"); empty when none did.
    std::string stopped_by;
    // With calibrate_frame: what it found.
    double calibrated_rotation_deg{0.0};
    bool calibrated_mirror{false};
    double calibration_residual_deg{0.0};
};

struct TrialSummary {
    int trials{0};
    double success_rate{0.0};
    std::optional<double> time_ratio_median;
    std::optional<double> time_ratio_p90;
    std::optional<double> hold_radius_um_median;
    std::optional<double> path_rms_um;  // pooled over every followed frame
    std::optional<double> path_completion_s_median;
    double latency_ms_median{0.0};
    double latency_ms_p99{0.0};
    int stopped_by_handedness_check{0};  // trials the live handedness check stopped
};

// The field magnitude a trial of this configuration uses (TrialConfig::field_mT).
double trialFieldMagnitude_mT(const TrialConfig& config);

// Runs trial `index` (seed = config.seed + index). `latencies_ms` receives every frame's loop
// latency. Throws std::invalid_argument for an impossible configuration.
// `events`: where the trial's devices log (the CLI's trials --verbose); null: a log of its own.
TrialResult runTrial(const TrialConfig& config, int index, std::vector<double>& latencies_ms,
                     std::shared_ptr<DeviceEventLog> events = nullptr);

TrialSummary summarize(const TrialConfig& config, std::span<const TrialResult> results,
                       std::span<const double> latencies_ms);

// Distance from a point to a polyline (for the cross-track error).
double distanceToPolyline_um(LabVec_um point, std::span<const LabVec_um> polyline);

}  // namespace microsteer::pipeline
