#include "microsteer/control/AdaptiveController.h"

#include <algorithm>
#include <cmath>

#include "microsteer/core/Angles.h"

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

AxialIdentification::Limits identificationLimits(const ControllerSettings& s) {
    return {s.axial_probe_step_rad, s.axial_max_turn_rad, s.axial_agreement_rad,
            s.axial_probe_settle_s};
}

// Room for the longest velocity window (adaptive_window_max_s, 1.47 s) at up to ~340 fps.
constexpr std::size_t kPositionCapacity = 512;

}  // namespace

AdaptiveController::AdaptiveController(const ControllerSettings& s)
    : s_(s)
    , positions_(kPositionCapacity)
    , offset_(offsetSettings(s))
    , identification_(identificationLimits(s)) {
    positions_.setNoiseModel(s.velocity_noise_model);
}

void AdaptiveController::reset() {
    positions_.reset();
    offset_.reset();
    velocity_ = {};
    has_initial_field_ = false;
    turn_limited_ = false;
    turn_sign_ = 0;
    turn_settled_from_s_ = -1e300;
    identification_.reset();
}

void AdaptiveController::setSettings(const ControllerSettings& s) {
    s_ = s;
    positions_.setNoiseModel(s.velocity_noise_model);
    offset_.setSettings(offsetSettings(s));
    identification_.setLimits(identificationLimits(s));
}

void AdaptiveController::observe(double time_s, LabVec_um position_um, bool learn_offset) {
    positions_.push(time_s, position_um);
    last_time_s_ = time_s;
    learning_ = learn_offset;
    const int n_min = positions_.positionsWithin(s_.adaptive_window_min_s);
    const int n_max = positions_.positionsWithin(s_.adaptive_window_max_s);
    velocity_ = s_.adaptive_n ? positions_.adaptive(s_.target_heading_snr, n_min, n_max)
                              : positions_.window(s_.velocity_window_s);
    if (velocity_.valid && learn_offset && velocity_.start_time_s >= turn_settled_from_s_ &&
        headingSteady()) {
        learnFromVelocity();
    }
}

void AdaptiveController::learnFromVelocity() {
    const auto add = [this] {
        return offset_.addSample(velocity_.start_time_s, velocity_.end_time_s,
                                 velocity_.velocity_um_s, velocity_.heading_snr);
    };
    const bool judge = s_.axial_offset && !identification_.identified() &&
                       identification_.judges(velocity_.start_time_s);
    if (!add() || !judge) {
        return;
    }
    const double sample =
        identification_.heldField().angle_rad() - velocity_.velocity_um_s.angle_rad();
    if (identification_.judge(sample) == ProbeVerdict::Disagrees) {
        // The earlier samples may come from a robot that had not turned yet: start again
        // from this one, taken after a step.
        offset_.forgetSamples();
        add();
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

Vec2 AdaptiveController::fieldDirectionToward(LabVec_um aim_um) {
    turn_limited_ = false;
    const LabVec_um d = aim_um - predictedPosition_um();
    if (d.squaredNorm() <= 0.0) {
        return {1.0, 0.0};
    }
    if (s_.axial_offset && !identification_.identified()) {
        return identifyingField(d.normalized());
    }
    if (!offset_.hasEstimate()) {
        if (has_initial_field_) {
            return initial_field_;
        }
        const LabVec_um b = d.normalized();
        return {b.x, b.y};
    }
    const Vec2 b = steadyLaw(d.normalized());
    if (s_.axial_offset && turn_limited_ && learning_ &&
        last_time_s_ - turn_limited_since_s_ > s_.axial_stuck_turn_s) {
        // The robot did not turn: identify again, from the field it swims under now.
        identification_.reset();
        identification_.hold(last_field_, last_time_s_);
        turn_sign_ = 0;
        return last_field_;
    }
    return b;
}

// The field for a desired heading: the heading turned by the offset estimate (axial: after
// the turn limit).
Vec2 AdaptiveController::steadyLaw(LabVec_um heading) {
    if (s_.axial_offset && velocity_.valid && velocity_.velocity_um_s.squaredNorm() > 0.0) {
        heading = limitTurn(heading);
    }
    if (!turn_limited_) {
        turn_sign_ = 0;
    }
    const LabVec_um b = heading.rotated(offset_.estimate_rad());
    return {b.x, b.y};
}

// Axial, not yet identified: hold the field until a sample is in, then step it.
Vec2 AdaptiveController::identifyingField(LabVec_um aim_direction) {
    if (!identification_.holding()) {
        identification_.hold({aim_direction.x, aim_direction.y}, last_time_s_);
    }
    if (!offset_.hasEstimate() || !identification_.readyToStep()) {
        return identification_.heldField();
    }
    return identification_.step(steadyLaw(aim_direction), last_time_s_);
}

// The field's two ends pull the easy axis alike: ask for a turn the robot can only make the
// right way round (less than 90 deg from where it swims now).
LabVec_um AdaptiveController::limitTurn(LabVec_um heading) {
    const LabVec_um now = velocity_.velocity_um_s.normalized();
    const double turn = std::atan2(now.cross(heading), now.dot(heading));
    const double limit = s_.axial_max_turn_rad;
    if (std::abs(turn) <= limit) {
        return heading;
    }
    // Near 180 deg the side of the turn is the velocity's noise: keep the side already
    // chosen until the rest of the turn is unambiguous.
    if (turn_sign_ == 0) {
        turn_limited_since_s_ = last_time_s_;
    }
    const bool keep_side = turn_sign_ != 0 && std::abs(turn) > kPi / 2.0;
    turn_sign_ = keep_side ? turn_sign_ : (turn > 0.0 ? 1 : -1);
    turn_limited_ = true;
    return now.rotated(turn_sign_ * limit);
}

void AdaptiveController::noteField(double time_s, Vec2 direction, bool on) {
    if (on) {
        last_field_ = direction;
    }
    if (on && turn_limited_) {
        turn_settled_from_s_ = time_s + s_.field_settle_s;
    }
    if (!on) {
        has_initial_field_ = false;
        if (!identification_.identified()) {
            identification_.reset();
        }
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
