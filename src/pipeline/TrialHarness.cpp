#include "microsteer/pipeline/TrialHarness.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "microsteer/core/Angles.h"
#include "microsteer/pipeline/LockstepRunner.h"

namespace microsteer::pipeline {

namespace {

double quantile(std::vector<double> values, double q) {
    if (values.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(values.begin(), values.end());
    const double pos = q * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, values.size() - 1);
    const double frac = pos - static_cast<double>(lo);
    return values[lo] * (1.0 - frac) + values[hi] * frac;
}

bool insideView(LabVec_um p, const ImageToLab& image_to_lab, int width_px, int height_px,
                double margin_um) {
    const PixelVec px = image_to_lab.toPixels(p);
    const double m = image_to_lab.toPixels(margin_um);
    return px.x >= m && px.y >= m && px.x <= width_px - 1 - m && px.y <= height_px - 1 - m;
}

// A drawn-like S curve: one sine period across the span, sampled every 0.5 um as a mouse
// would, starting at `start` and running along `direction_rad`.
std::vector<LabVec_um> sCurve(LabVec_um start, double direction_rad, double span_um,
                              double amplitude_um) {
    std::vector<LabVec_um> points;
    const int n = static_cast<int>(span_um / 0.5);
    for (int i = 0; i <= n; ++i) {
        const double u = static_cast<double>(i) / n;
        const LabVec_um local{u * span_um, amplitude_um * std::sin(2.0 * kPi * u)};
        points.push_back(start + local.rotated(direction_rad));
    }
    return points;
}

double polylineLength_um(std::span<const LabVec_um> line) {
    double length = 0.0;
    for (std::size_t i = 1; i < line.size(); ++i)
        length += (line[i] - line[i - 1]).norm();
    return length;
}

// calibrate-frame with the selected robot, then its frame applied: what a user does first at
// a microscope whose camera is turned or mirrored. Returns why it failed, empty on success.
std::string calibrateFrameFirst(LockstepRunner& runner, const PipelineSettings& settings,
                                TrialResult& result) {
    FrameCalibrationSettings calibration;
    calibration.field_magnitude_mT = settings.control.field_magnitude_mT;
    runner.post(Arm{});
    runner.post(CalibrateFrame{calibration});
    const double limit_s =
        2.0 * calibration.headings * (calibration.settle_s + calibration.measure_s);
    const double t0 = runner.lastFrame()->source_time_s;
    while (true) {
        if (Result<void> r = runner.step(); !r)
            return "calibrate-frame: " + r.error().message;
        ++result.frames;
        if (runner.core().fault())
            return "calibrate-frame: " + runner.core().fault()->message;
        const auto& status = runner.core().frameCalibration();
        if (status && !status->running) {
            if (!status->fit)
                return "calibrate-frame: " + status->failure;
            if (!status->fit->confident)
                return "calibrate-frame: " + status->fit->verdict;
            result.calibrated_rotation_deg = status->fit->frame.rotation_deg();
            result.calibrated_mirror = status->fit->frame.mirrored();
            result.calibration_residual_deg = status->fit->residual_rms_deg;
            runner.post(
                SetCameraToCoilFrame{result.calibrated_rotation_deg, result.calibrated_mirror});
            return {};
        }
        if (runner.lastFrame()->source_time_s - t0 > limit_s)
            return "calibrate-frame: no result in time";
    }
}

}  // namespace

double distanceToPolyline_um(LabVec_um p, std::span<const LabVec_um> line) {
    if (line.empty())
        return std::numeric_limits<double>::infinity();
    double best = (p - line.front()).norm();
    for (std::size_t i = 1; i < line.size(); ++i) {
        const LabVec_um a = line[i - 1];
        const LabVec_um ab = line[i] - a;
        const double len2 = ab.squaredNorm();
        const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, (p - (a + ab * u)).norm());
    }
    return best;
}

double trialFieldMagnitude_mT(const TrialConfig& config) {
    const bool induced = config.magnetic_model == sim::MagneticModelKind::Induced;
    return config.field_mT.value_or(induced ? 2.0 : 1.0);
}

double rollingSpeed_um_s(const TrialConfig& config) {
    const sim::SimulationSettings world;
    return world.rolling_efficiency * world.bead_radius_um * 2.0 * kPi *
           config.rolling_frequency_Hz;
}

namespace {

// Closed-loop rolling: a roller without fuel, the field mode, and the coils' axes turned
// against the camera by `coil_rotation_rad` (a camera mount no one measured).
void setUpRolling(const TrialConfig& config, double coil_rotation_rad, PipelineSettings& settings) {
    settings.simulation.speed_um_s = 0.0;
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(coil_rotation_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    settings.simulation.actuation_mT_per_A = turn * sim::idealPairsActuationMatrix();
    settings.field.mode = FieldMode::ClosedLoopRolling;
    settings.field.rolling_amplitude_mT = config.rolling_amplitude_mT;
    settings.field.rolling_frequency_Hz = config.rolling_frequency_Hz;
}

void checkTrialConfig(const TrialConfig& config) {
    if (config.speed_um_s <= 0.0 && !config.rolling)
        throw std::invalid_argument("speed must be positive");
    if (config.rolling && !(config.rolling_frequency_Hz > 0.0 && config.rolling_amplitude_mT > 0.0))
        throw std::invalid_argument("rolling needs a positive frequency and amplitude");
    if (config.fps <= 0.0)
        throw std::invalid_argument("fps must be positive");
}

// The random angles of one trial's geometry, drawn from its own seed (the world has its own
// stream). The order of the draws is part of each seed's trial: keep it.
struct TrialAngles {
    explicit TrialAngles(std::uint64_t seed) : rng(seed * 0x9E3779B97F4A7C15ULL + 17) {}
    double next() { return angle(rng); }

    std::mt19937_64 rng;
    std::uniform_real_distribution<double> angle{-kPi, kPi};
};

// The simulated world of one trial, from its config and seed.
void setUpWorld(const TrialConfig& config, std::uint64_t seed, double start_heading_rad,
                sim::SimulationSettings& world) {
    sim::applyWorldPreset(config.world, world);
    world.seed = seed;
    world.width_px = config.width_px;
    world.height_px = config.height_px;
    world.um_per_px = config.um_per_px;
    world.fps = config.fps;
    world.speed_um_s = config.speed_um_s;
    world.noise_scale = config.noise_scale;
    world.offset_steady_drift_deg_per_min = config.offset_drift_deg_per_min;
    world.offset_drift_deg_per_min = config.offset_walk_deg_per_min;
    world.actuation_latency_s = config.latency_ms / 1000.0;
    world.distractor_count = config.distractors;
    world.magnetic_model = config.magnetic_model;
    world.realtime = false;
    world.start_heading_deg = radToDeg(start_heading_rad);
    world.camera_rotation_deg = config.camera_rotation_deg;
    world.camera_mirror = config.camera_mirror;
}

// The controller (and, for rolling trials, the field mode and the turned coils).
void setUpControl(const TrialConfig& config, TrialAngles& angles, PipelineSettings& settings,
                  TrialResult& result) {
    settings.control = control::ControllerSettings::forMode(config.mode);
    settings.control.planner_enabled = false;
    if (config.rolling) {
        // Drawn only for rolling trials, so the other trials' geometry stays as it was.
        const double coil_rotation_rad = angles.next();
        setUpRolling(config, coil_rotation_rad, settings);
        // The rolling heading comes out turned by the coil rotation; the controller's offset
        // (angle of the commanded heading minus angle of the velocity) is its negative.
        result.true_offset_deg = radToDeg(-coil_rotation_rad);
    }
    const bool induced = config.magnetic_model == sim::MagneticModelKind::Induced;
    settings.control.field_magnitude_mT = trialFieldMagnitude_mT(config);
    // The experimenter knows the kind of bead: an induced moment is known only modulo 180 deg.
    settings.control.axial_offset = induced && config.axial_offset_when_induced;
    settings.control.velocity_noise_model = config.velocity_noise_model;
}

// Where a trial's task is, in the image's lab coordinates.
struct TaskGeometry {
    std::vector<LabVec_um> drawn_path;  // path task only
    LabVec_um target{};
    LabVec_um start{};
};

// The task: a target at a fixed distance in a random direction that stays in view, or an
// S curve through the centre. Sets the trial's straight-line time.
TaskGeometry placeTask(const TrialConfig& config, const ImageToLab& image_to_lab,
                       TrialAngles& angles, TrialResult& result) {
    const double speed_um_s = config.rolling ? rollingSpeed_um_s(config) : config.speed_um_s;
    const LabVec_um centre =
        image_to_lab.toLab(PixelVec{(config.width_px - 1) / 2.0, (config.height_px - 1) / 2.0});
    TaskGeometry task;
    task.start = centre;
    const double margin_um = 15.0;
    if (config.task == TrialTask::Target) {
        bool placed = false;
        for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
            task.target = centre + LabVec_um::fromAngle(angles.next(), config.distance_um);
            placed =
                insideView(task.target, image_to_lab, config.width_px, config.height_px, margin_um);
        }
        if (!placed)
            throw std::invalid_argument("the target distance does not fit in the view");
        result.straight_line_s = config.distance_um / speed_um_s;
    } else {
        bool placed = false;
        for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
            const double direction = angles.next();
            task.start = centre - LabVec_um::fromAngle(direction, config.path_span_um / 2.0);
            task.drawn_path =
                sCurve(task.start, direction, config.path_span_um, config.path_amplitude_um);
            placed = std::all_of(task.drawn_path.begin(), task.drawn_path.end(), [&](LabVec_um p) {
                return insideView(p, image_to_lab, config.width_px, config.height_px, margin_um);
            });
        }
        if (!placed)
            throw std::invalid_argument("the path does not fit in the view");
        task.target = task.drawn_path.back();
        result.straight_line_s = polylineLength_um(task.drawn_path) / speed_um_s;
    }
    return task;
}

// The first frame: "click" the robot where the experimenter sees it, (calibrate the frame,)
// arm, give the task. Returns why the trial cannot start, empty when it started.
std::string startTask(const TrialConfig& config, const PipelineSettings& settings,
                      const ImageToLab& image_to_lab, const TaskGeometry& task,
                      LockstepRunner& runner, TrialResult& result) {
    if (Result<void> r = runner.step(); !r)
        return "no first frame: " + r.error().message;
    const GroundTruth& truth0 = *runner.lastFrame()->ground_truth;
    if (!config.rolling)
        result.true_offset_deg = radToDeg(truth0.particles.front().moment_offset_rad);
    const double diameter_px = image_to_lab.toPixels(2.0 * settings.simulation.bead_radius_um);
    runner.post(SelectRobotAt{image_to_lab.toPixels(truth0.particles.front().position_um),
                              2.0 * diameter_px});
    if (config.calibrate_frame) {
        if (std::string failed = calibrateFrameFirst(runner, settings, result); !failed.empty())
            return failed;
        // The clock starts now, from where the calibration left the robot.
        if (config.task == TrialTask::Target)
            result.straight_line_s =
                (runner.lastFrame()->ground_truth->particles.front().position_um - task.target)
                    .norm() /
                config.speed_um_s;
    }
    runner.post(Arm{});
    if (config.task == TrialTask::Target)
        runner.post(SetTarget{task.target});
    else
        runner.post(SetPath{task.drawn_path});
    return {};
}

// What the frames of a running trial have shown so far.
struct TrialObservations {
    std::optional<double> arrived_at;  // seconds after the task was given
    std::vector<double> hold_distances;
    std::vector<double> latencies;
    bool following = false;  // a path trial before the path's end
};

// Steps the loop until the trial ends: arrived (and held, for a target), stopped, lost, or
// out of time. A failure is written to `result`.
void runTask(const TrialConfig& config, const TaskGeometry& task, LockstepRunner& runner,
             TrialResult& result, TrialObservations& seen) {
    const double t0 = runner.lastFrame()->source_time_s;
    const double deadline_s = config.timeout_factor * result.straight_line_s;
    seen.following = config.task == TrialTask::Path;
    while (true) {
        if (Result<void> r = runner.step(); !r) {
            result.failure = "source ended: " + r.error().message;
            break;
        }
        ++result.frames;
        const TelemetrySample& t = runner.telemetry();
        seen.latencies.push_back(t.loop_latency_ms);
        const double elapsed = runner.lastFrame()->source_time_s - t0;
        const LabVec_um robot = runner.lastFrame()->ground_truth->particles.front().position_um;
        const double to_target = (robot - task.target).norm();

        if (const auto& fault = runner.core().fault()) {
            result.stopped_by = std::string(toString(fault->reason));
            result.failure = "stopped: " + result.stopped_by;
            break;
        }
        if (t.track_state == RobotTrackState::Lost) {
            result.failure = "the tracker lost the robot";
            break;
        }
        if (seen.following) {
            const double cross_track = distanceToPolyline_um(robot, task.drawn_path);
            result.path_squared_error_sum_um2 += cross_track * cross_track;
            ++result.path_samples;
            const bool at_end =
                t.phase == std::string_view("holding") || t.phase == std::string_view("done");
            if (at_end && to_target <= config.arrival_um + 5.0)
                seen.following = false;
        }
        if (!seen.arrived_at && !seen.following && to_target <= config.arrival_um) {
            seen.arrived_at = elapsed;
        }
        if (seen.arrived_at) {
            // A path trial ends at the path's end; a target trial measures the hold first.
            if (config.task == TrialTask::Path || elapsed - *seen.arrived_at >= config.hold_s)
                break;
            seen.hold_distances.push_back(to_target);
        } else if (elapsed > deadline_s) {
            std::ostringstream why;
            why << "not there within " << config.timeout_factor << "x the straight-line time";
            result.failure = why.str();
            break;
        }
    }
}

// The trial's figures, from what its frames showed.
void scoreTrial(const LockstepRunner& runner, const TrialObservations& seen, TrialResult& result,
                std::vector<double>& latencies_ms) {
    result.final_offset_estimate_deg = radToDeg(runner.telemetry().offset_estimate_rad);
    if (result.path_samples > 0)
        result.path_rms_um = std::sqrt(result.path_squared_error_sum_um2 / result.path_samples);
    if (seen.arrived_at && result.failure.empty()) {
        result.success = true;
        result.arrival_s = *seen.arrived_at;
        result.time_ratio = *seen.arrived_at / result.straight_line_s;
        result.hold_radius_um = quantile(seen.hold_distances, 0.5);
    }
    result.latency_ms_median = quantile(seen.latencies, 0.5);
    result.latency_ms_p99 = quantile(seen.latencies, 0.99);
    latencies_ms.insert(latencies_ms.end(), seen.latencies.begin(), seen.latencies.end());
}

}  // namespace

TrialResult runTrial(const TrialConfig& config, int index, std::vector<double>& latencies_ms,
                     std::shared_ptr<DeviceEventLog> events) {
    checkTrialConfig(config);
    TrialResult result;
    result.index = index;
    result.seed = config.seed + static_cast<std::uint64_t>(index);
    TrialAngles angles(result.seed);

    PipelineSettings settings;
    sim::SimulationSettings& world = settings.simulation;
    setUpWorld(config, result.seed, angles.next(), world);
    const ImageToLab image_to_lab = world.imageToLab();
    setUpControl(config, angles, settings, result);
    const TaskGeometry task = placeTask(config, image_to_lab, angles, result);
    // The task is drawn in the image; the world places the robot in the coil axes.
    world.start_position_um = world.cameraMount().toWorld(task.start);

    Result<Devices> devices = openDevices(settings, {}, std::move(events));
    if (!devices)
        throw std::invalid_argument(devices.error().message);
    LockstepRunner runner(std::move(devices.value()), settings);
    if (std::string failed = startTask(config, settings, image_to_lab, task, runner, result);
        !failed.empty()) {
        result.failure = failed;
        return result;
    }
    TrialObservations seen;
    runTask(config, task, runner, result, seen);
    scoreTrial(runner, seen, result, latencies_ms);
    return result;
}

TrialSummary summarize(const TrialConfig& config, std::span<const TrialResult> results,
                       std::span<const double> latencies_ms) {
    TrialSummary s;
    s.trials = static_cast<int>(results.size());
    std::vector<double> ratios, holds, completions;
    double squared = 0.0;
    int samples = 0;
    int successes = 0;
    for (const TrialResult& r : results) {
        squared += r.path_squared_error_sum_um2;
        samples += r.path_samples;
        if (r.stopped_by == toString(FieldOffReason::WrongHandedness))
            ++s.stopped_by_handedness_check;
        if (!r.success)
            continue;
        ++successes;
        ratios.push_back(r.time_ratio);
        holds.push_back(r.hold_radius_um);
        completions.push_back(r.arrival_s);
    }
    s.success_rate = s.trials > 0 ? static_cast<double>(successes) / s.trials : 0.0;
    if (!ratios.empty()) {
        s.time_ratio_median = quantile(ratios, 0.5);
        s.time_ratio_p90 = quantile(ratios, 0.9);
    }
    if (config.task == TrialTask::Target && !holds.empty())
        s.hold_radius_um_median = quantile(holds, 0.5);
    if (config.task == TrialTask::Path) {
        if (samples > 0)
            s.path_rms_um = std::sqrt(squared / samples);
        if (!completions.empty())
            s.path_completion_s_median = quantile(completions, 0.5);
    }
    const std::vector<double> all(latencies_ms.begin(), latencies_ms.end());
    s.latency_ms_median = all.empty() ? 0.0 : quantile(all, 0.5);
    s.latency_ms_p99 = all.empty() ? 0.0 : quantile(all, 0.99);
    return s;
}

}  // namespace microsteer::pipeline
