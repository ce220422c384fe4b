#include "microsteer/control/AdaptiveController.h"

#include <algorithm>
#include <cmath>

namespace microsteer::control {
namespace {

OffsetEstimatorSettings offsetSettings(const ControllerSettings& s) {
    OffsetEstimatorSettings o;
    o.window_s = s.offset_window_s;
    o.settle_s = s.field_settle_s;
    o.alignment_90deg_s = s.field_alignment_90deg_s;
    o.field_change_threshold_rad = s.field_change_threshold_rad;
    o.outlier_threshold_rad = s.outlier_threshold_rad;
    o.min_speed_um_s = s.min_speed_um_s;
    o.min_sample_snr = s.min_sample_snr;
    o.axial = s.axial_offset;
    return o;
}

// Room for the longest velocity window (adaptive_window_max_s, 1.47 s) at up to ~340 fps.
constexpr std::size_t kPositionCapacity = 512;

}  // namespace

AdaptiveController::AdaptiveController(const ControllerSettings& s)
    : s_(s), positions_(kPositionCapacity), offset_(offsetSettings(s)) {}

void AdaptiveController::reset() {
    positions_.reset();
    offset_.reset();
    velocity_ = {};
    has_initial_field_ = false;
}

void AdaptiveController::setSettings(const ControllerSettings& s) {
    s_ = s;
    offset_.setSettings(offsetSettings(s));
}

void AdaptiveController::observe(double time_s, LabVec_um position_um, bool learn_offset) {
    positions_.push(time_s, position_um);
    const int n_min = positions_.positionsWithin(s_.adaptive_window_min_s);
    const int n_max = positions_.positionsWithin(s_.adaptive_window_max_s);
    velocity_ = s_.adaptive_n ? positions_.adaptive(s_.target_heading_snr, n_min, n_max)
                              : positions_.window(s_.velocity_window_s);
    if (velocity_.valid && learn_offset && headingSteady()) {
        offset_.addSample(velocity_.start_time_s, velocity_.end_time_s, velocity_.velocity_um_s,
                          velocity_.heading_snr);
    }
}

bool AdaptiveController::headingSteady() const {
    if (!(s_.steady_heading_tolerance_rad > 0.0)) {
        return true;
    }
    const VelocityEstimate before =
        positions_.lastNBefore(velocity_.samples, velocity_.samples - 1);
    if (!before.valid || before.samples < velocity_.samples) {
        return false;
    }
    const LabVec_um a = before.velocity_um_s;
    const LabVec_um b = velocity_.velocity_um_s;
    return std::abs(std::atan2(a.cross(b), a.dot(b))) < s_.steady_heading_tolerance_rad;
}

LabVec_um AdaptiveController::predictedPosition_um() const {
    if (positions_.empty()) {
        return {};
    }
    const LabVec_um p = positions_.latestPosition_um();
    if (!velocity_.valid) {
        return p;
    }
    return p + velocity_.velocity_um_s * s_.expected_latency_s;
}

Vec2 AdaptiveController::fieldDirectionToward(LabVec_um aim_um) const {
    const LabVec_um d = aim_um - predictedPosition_um();
    if (d.squaredNorm() <= 0.0) {
        return {1.0, 0.0};
    }
    if (!offset_.hasEstimate()) {
        if (has_initial_field_) {
            return initial_field_;
        }
        const LabVec_um b = d.normalized();
        return {b.x, b.y};
    }
    LabVec_um heading = d.normalized();
    if (s_.axial_offset && velocity_.valid && velocity_.velocity_um_s.squaredNorm() > 0.0) {
        // The field's two ends pull the easy axis alike: ask for a turn the robot can only
        // make the right way round (less than 90 deg from where it swims now).
        const LabVec_um now = velocity_.velocity_um_s.normalized();
        const double turn = std::atan2(now.cross(heading), now.dot(heading));
        const double limit = s_.axial_max_turn_rad;
        if (std::abs(turn) > limit) {
            heading = now.rotated(turn > 0.0 ? limit : -limit);
        }
    }
    const LabVec_um b = heading.rotated(offset_.estimate_rad());
    return {b.x, b.y};
}

void AdaptiveController::noteField(double time_s, Vec2 direction, bool on) {
    if (!on) {
        has_initial_field_ = false;
    } else if (!has_initial_field_ && !offset_.hasEstimate()) {
        has_initial_field_ = true;
        initial_field_ = direction;
    }
    offset_.noteField(time_s, direction, on);
}

void AdaptiveController::trackLost(double time_s) {
    positions_.reset();
    velocity_ = {};
    // The robot wandered unobserved: treat it like a field change.
    offset_.noteField(time_s, {}, false);
}

}  // namespace microsteer::control
