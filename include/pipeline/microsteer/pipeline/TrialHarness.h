#pragma once
// Whole closed-loop trials in the simulated world, through the real tracker (never ground
// truth), as fast as the CPU allows: the proof that a controller does what it claims.
// `microsteer-cli trials` prints the summary; docs/control.md describes the tasks.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "microsteer/control/ControllerSettings.h"
#include "microsteer/core/Vec2.h"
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
};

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
};

// Runs trial `index` (seed = config.seed + index). `latencies_ms` receives every frame's loop
// latency. Throws std::invalid_argument for an impossible configuration.
TrialResult runTrial(const TrialConfig& config, int index, std::vector<double>& latencies_ms);

TrialSummary summarize(const TrialConfig& config, std::span<const TrialResult> results,
                       std::span<const double> latencies_ms);

// Distance from a point to a polyline (for the cross-track error).
double distanceToPolyline_um(LabVec_um point, std::span<const LabVec_um> polyline);

}  // namespace microsteer::pipeline
