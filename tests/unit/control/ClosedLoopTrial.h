#pragma once
// Runs the SteeringController against the KinematicSwimmer frame by frame, the way the loop
// thread does: measure -> update -> the field takes effect after a small latency and lasts
// until the next frame.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "KinematicSwimmer.h"
#include "microsteer/control/PathTools.h"
#include "microsteer/control/SteeringController.h"

namespace microsteer::control::testing {

struct TrialWorld {
    SwimmerParams swimmer{};
    double fps{30.0};
    double actuation_latency_s{0.002};
};

struct TargetTrialResult {
    bool reached{false};
    double time_to_target_s{0.0};
    double straight_line_s{0.0};
    double time_ratio{0.0};
    double hold_radius_um{0.0};  // median distance from the target while holding
    double final_offset_error_rad{0.0};
};

inline double median(std::vector<double> v) {
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Target task: from the origin to a target distance_um away; success = closer than the
// arrival threshold within time_limit_factor x the straight-line time; then hold for hold_s.
inline TargetTrialResult runTargetTrial(const ControllerSettings& settings, TrialWorld world,
                                        double distance_um, double target_angle_rad,
                                        double start_heading_rad, unsigned seed,
                                        double time_limit_factor = 3.0, double hold_s = 10.0) {
    KinematicSwimmer robot(world.swimmer, {0.0, 0.0}, start_heading_rad, seed);
    SteeringController controller(settings);
    const LabVec_um target = LabVec_um::fromAngle(target_angle_rad, distance_um);
    controller.setGoal(Goal{target, {}});
    TargetTrialResult r;
    r.straight_line_s = distance_um / world.swimmer.speed_um_s;
    const double dt = 1.0 / world.fps;
    const double limit_s = time_limit_factor * r.straight_line_s;
    std::vector<double> hold_d;
    FieldVector_mT field{};
    bool on = false;
    double t = 0.0;
    double arrived_at = -1.0;
    while (t < limit_s + hold_s + 1e-9) {
        ControlInput in;
        in.time_s = t;
        in.robot_position_um = robot.measured();
        in.robot_valid = true;
        const ControlOutput out = controller.update(in);
        const double true_d = (robot.position_um() - target).norm();
        if (arrived_at < 0.0 && out.phase == ControlPhase::Holding) {
            arrived_at = t;
        }
        if (arrived_at >= 0.0) {
            hold_d.push_back(true_d);
            if (t - arrived_at >= hold_s) {
                r.final_offset_error_rad =
                    wrapAngle_rad(out.offset_estimate_rad - robot.alpha_rad());
                break;
            }
        } else if (t > limit_s) {
            break;
        }
        robot.advance(world.actuation_latency_s, field, on);
        field = out.field_mT;
        on = out.field_on;
        robot.advance(dt - world.actuation_latency_s, field, on);
        t += dt;
    }
    r.reached = arrived_at >= 0.0 && arrived_at <= limit_s;
    r.time_to_target_s = arrived_at;
    r.time_ratio = arrived_at >= 0.0 ? arrived_at / r.straight_line_s : 0.0;
    r.hold_radius_um = median(hold_d);
    return r;
}

// An S curve 150 µm wide, as a hand would draw it: a point every ~1.5 µm with 0.3 µm jitter.
inline std::vector<LabVec_um> drawnSCurve(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> jitter(0.0, 0.3);
    std::vector<LabVec_um> pts;
    for (double x = 0.0; x <= 150.0 + 1e-9; x += 1.5) {
        const double y = 30.0 * std::sin(2.0 * std::numbers::pi * x / 150.0);
        pts.push_back({x + jitter(rng), y + jitter(rng)});
    }
    pts.front() = {0.0, 0.0};
    return pts;
}

inline std::vector<LabVec_um> idealSCurve() {
    std::vector<LabVec_um> pts;
    for (double x = 0.0; x <= 150.0 + 1e-9; x += 0.1) {
        pts.push_back({x, 30.0 * std::sin(2.0 * std::numbers::pi * x / 150.0)});
    }
    return pts;
}

struct PathTrialResult {
    bool completed{false};
    double completion_s{0.0};
    double rms_cross_track_um{0.0};
};

// Path task: start at the path's first point, follow to the end (cross-track error of the
// true position against the ideal curve, every frame until the controller reports done).
inline PathTrialResult runPathTrial(const ControllerSettings& settings, TrialWorld world,
                                    double start_heading_rad, unsigned seed,
                                    double limit_s = 80.0) {
    ControllerSettings s = settings;
    s.end_of_path = EndOfPath::Stop;
    KinematicSwimmer robot(world.swimmer, {0.0, 0.0}, start_heading_rad, seed);
    SteeringController controller(s);
    controller.setGoal(Goal{std::nullopt, drawnSCurve(seed)});
    const std::vector<LabVec_um> ideal = idealSCurve();
    PathTrialResult r;
    const double dt = 1.0 / world.fps;
    FieldVector_mT field{};
    bool on = false;
    double sum_sq = 0.0;
    int n = 0;
    for (double t = 0.0; t < limit_s; t += dt) {
        ControlInput in;
        in.time_s = t;
        in.robot_position_um = robot.measured();
        in.robot_valid = true;
        const ControlOutput out = controller.update(in);
        if (out.phase == ControlPhase::Done) {
            r.completed = true;
            r.completion_s = t;
            break;
        }
        const double e = distanceToPath_um(ideal, robot.position_um());
        sum_sq += e * e;
        ++n;
        robot.advance(world.actuation_latency_s, field, on);
        field = out.field_mT;
        on = out.field_on;
        robot.advance(dt - world.actuation_latency_s, field, on);
    }
    r.rms_cross_track_um = n > 0 ? std::sqrt(sum_sq / n) : 0.0;
    return r;
}

}  // namespace microsteer::control::testing
