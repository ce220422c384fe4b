#pragma once
// Every tunable of the steering controller, with the defaults the trials were run with.
// Units are in the names; angles in radians.

#include <cstddef>
#include <optional>
#include <string_view>

#include "microsteer/core/Angles.h"

namespace microsteer::control {

// Paper: Algorithm 1 exactly as published (fixed N, field held for N positions).
// PaperAsCoded: Algorithm 1 as the authors' own code runs it (field re-aimed every frame,
// rotation updated every 20 frames from the mean of the last 40 angles; PaperAsCodedController).
// Adaptive: N from the heading SNR, offset estimated every frame, latency compensated.
enum class ControllerMode { Paper = 1, Adaptive, PaperAsCoded };

// "paper", "paper-as-coded", "adaptive".
const char* toString(ControllerMode mode);
// The inverse of toString; nullopt for anything else.
std::optional<ControllerMode> parseControllerMode(std::string_view text);

// NodeByNode: Algorithm 2 (aim at node i until closer than arrival_threshold_um, then i+1).
// PurePursuit: aim at the point lookahead_um ahead of the robot's projection on the path.
enum class PathFollowing { NodeByNode = 1, PurePursuit };

// What to do after the last node: orbit it (Hold) or switch the field off (Stop).
enum class EndOfPath { Hold = 1, Stop };

// How the velocity's noise is estimated from the window's steps (VelocityEstimator):
// IndependentSteps: every step's error is independent (Brownian motion dominates a step).
// Covariance: the steps' lag-1 covariance separates the tracker's position error, which
// cancels in the window's mean, from diffusion, which does not (a fast camera's case).
enum class VelocityNoiseModel { IndependentSteps = 1, Covariance };

struct ControllerSettings {
    ControllerMode mode{ControllerMode::Adaptive};
    // In-plane field magnitude; the direction is what the controller chooses.
    double field_magnitude_mT{1.0};

    // --- velocity estimate ---
    // The paper's N: positions per Algorithm 1 iteration (10 frames = 0.33 s at 30 fps).
    int paper_window_n{10};
    // Adaptive mode with adaptive_n=false: velocity over this many seconds (frame-rate free).
    double velocity_window_s{0.33};
    // Adaptive mode: pick the smallest N whose heading SNR reaches target_heading_snr.
    bool adaptive_n{true};
    // SNR 8 is a heading noise of about 1/8 rad = 7 deg per sample, averaged further below.
    double target_heading_snr{8.0};
    // The N it picks spans at least / at most this long (first to last position). In seconds,
    // not frames, so a faster camera averages over as long a time with more positions: as
    // frame counts (4 and 45, these spans at 30 fps) a 200 fps camera was held to 0.22 s
    // and its velocity was noisier than at 30 fps (docs/performance.md, "Frame rate").
    double adaptive_window_min_s{0.1};
    double adaptive_window_max_s{1.47};
    VelocityNoiseModel velocity_noise_model{VelocityNoiseModel::IndependentSteps};

    // --- paper-as-coded (the authors' code; see PaperAsCodedController) ---
    int as_coded_velocity_frames{15};
    int as_coded_theta_window{40};
    int as_coded_update_every{20};
    double as_coded_min_speed_um_s{0.345};
    // The lab's orient mode adds Bz = 0.5 of the in-plane field (control_class.py).
    double as_coded_bz_fraction{0.5};

    // --- offset estimate (adaptive) ---
    // Sliding window of the circular mean; 4 s follows a 30 deg/min drift with ~1 deg lag.
    double offset_window_s{4.0};
    // Samples whose velocity window starts less than this after a big field change are
    // excluded: the moment needs ~0.5 s at 1 mT to align with a new field direction.
    double field_settle_s{0.2};
    // Time for the robot to follow a 90 deg turn of the field; bigger turns need longer
    // (a reversal about twice this). See OffsetEstimatorSettings.
    double field_alignment_90deg_s{0.5};
    // While holding, the robot turns all the time and its heading lags the field: no
    // offset samples are taken then (the estimate from the approach is kept).
    bool learn_offset_while_holding{false};
    // A sample is used only if the heading is steady: the velocity over the window and over
    // the window just before it differ by less than this (model-free: catches a robot still
    // turning after a field change, whatever k is).
    double steady_heading_tolerance_rad{degToRad(25.0)};
    // A field direction change larger than this (relative to the last reference) restarts
    // the settle time.
    double field_change_threshold_rad{degToRad(20.0)};
    // Once the estimate is confident, samples further than this from it are rejected.
    double outlier_threshold_rad{degToRad(50.0)};
    // Samples slower than this, or with a heading SNR below min_sample_snr, are ignored.
    double min_speed_um_s{2.0};
    double min_sample_snr{3.0};
    // An induced moment (a paramagnetic cap, sim magnetic_model "induced"): reversing the
    // field does not reverse the robot, so the offset is learnt modulo 180 deg, and the
    // robot, which turns to whichever end of its easy axis is nearer the field, is asked for
    // at most axial_max_turn_rad away from its measured heading per frame (a bigger turn
    // could flip it the wrong way). docs/control.md, "Induced moments".
    bool axial_offset{false};
    double axial_max_turn_rad{degToRad(45.0)};
    // Until the axial offset is identified the field moves in held steps of at least
    // axial_probe_step_rad (and at most axial_max_turn_rad); it is identified when the first
    // samples after two steps agree within axial_agreement_rad (AxialIdentification.h).
    // A step's sample is judged from a velocity window starting axial_probe_settle_s after
    // it (and with a steady heading, as every sample). Longer is less biased but slower: 0.5 s
    // doubled the path error of the trials that start well (docs/control.md).
    double axial_probe_step_rad{degToRad(25.0)};
    double axial_agreement_rad{degToRad(20.0)};
    double axial_probe_settle_s{0.2};
    // A turn still limited after this long has not happened (a U-turn takes 1.3 s at 2 mT):
    // the estimate is wrong by about 45 deg, where the limited field leaves the robot on its
    // course, and is identified again.
    double axial_stuck_turn_s{2.0};

    // --- goals ---
    // Target reached / node reached when closer than this.
    double arrival_threshold_um{4.0};
    // Drawn paths are resampled to this node spacing (after smoothing).
    double node_spacing_um{8.0};
    // Moving-average half width used to smooth a drawn path before resampling.
    double path_smoothing_um{3.0};
    PathFollowing path_following{PathFollowing::PurePursuit};
    double lookahead_um{3.0};
    EndOfPath end_of_path{EndOfPath::Hold};

    // --- planner (target goals only) ---
    bool planner_enabled{false};
    // Obstacles are inflated by their radius + robot_radius_um + obstacle_margin_um.
    double obstacle_margin_um{3.0};
    double robot_radius_um{2.35};
    double planner_cell_um{2.0};
    // Border of free space around start, goal and obstacles in the planning grid.
    double planner_border_um{30.0};
    // Do not replan more often than this (an obstacle that keeps moving would thrash).
    double replan_min_interval_s{0.5};

    // --- holding ---
    // The robot cannot stop: at the target it keeps being steered at the target point and
    // orbits it. If it is pushed further than this away, the controller approaches again.
    double hold_release_um{20.0};

    // --- latency ---
    // Expected time from the frame's capture to the field taking effect (processing plus
    // about half a frame period, since a command lasts one frame). Adaptive mode steers
    // from the position predicted this far ahead; paper mode ignores it.
    double expected_latency_s{0.02};
    // A gap in valid positions longer than this restarts the velocity history.
    double max_track_gap_s{0.5};

    // --- safety ---
    // Stop (coils to zero, fault) when the robot keeps turning against the field's turn: a
    // mirrored camera the camera-to-coil frame does not know (control/HandednessCheck.h).
    bool handedness_check{true};

    // The defaults for a mode: both paper modes use Algorithm 2 (node by node) and no latency
    // compensation, as published (and as the lab's run_orient does); Adaptive uses pure
    // pursuit.
    static ControllerSettings forMode(ControllerMode m) {
        ControllerSettings s;
        s.mode = m;
        if (m == ControllerMode::Paper || m == ControllerMode::PaperAsCoded) {
            s.path_following = PathFollowing::NodeByNode;
            s.expected_latency_s = 0.0;
            s.adaptive_n = false;
        }
        return s;
    }
};

}  // namespace microsteer::control
