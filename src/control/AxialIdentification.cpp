#include "microsteer/control/AxialIdentification.h"

#include <algorithm>
#include <cmath>

#include "microsteer/core/Angles.h"

namespace microsteer::control {
namespace {

// a - b as axes: alpha and alpha + 180 deg are the same offset.
double axialDifference_rad(double a_rad, double b_rad) {
    return wrapAngle_rad(2.0 * (a_rad - b_rad)) / 2.0;
}

}  // namespace

AxialIdentification::AxialIdentification(Limits limits) : limits_(limits) {}

void AxialIdentification::reset() {
    identified_ = false;
    has_field_ = false;
    sampled_ = false;
    has_previous_ = false;
    side_ = 0;
}

void AxialIdentification::hold(Vec2 field, double time_s) {
    has_field_ = true;
    field_ = field;
    held_since_s_ = time_s;
    sampled_ = false;
}

ProbeVerdict AxialIdentification::judge(double sample_rad) {
    sampled_ = true;
    ProbeVerdict verdict = ProbeVerdict::First;
    if (has_previous_) {
        const double stepped =
            std::abs(axialDifference_rad(field_.angle_rad(), previous_field_.angle_rad()));
        const bool agree =
            std::abs(axialDifference_rad(sample_rad, previous_sample_rad_)) < limits_.agreement_rad;
        verdict = agree ? ProbeVerdict::Agrees : ProbeVerdict::Disagrees;
        // Agreement across a real step is the proof; under one field it proves nothing.
        identified_ = agree && stepped >= 0.5 * limits_.min_step_rad;
    }
    has_previous_ = true;
    previous_field_ = field_;
    previous_sample_rad_ = sample_rad;
    return verdict;
}

Vec2 AxialIdentification::step(Vec2 wanted, double time_s) {
    const double turn = std::atan2(field_.cross(wanted), field_.dot(wanted));
    if (side_ == 0 || std::abs(turn) <= kPi / 2.0) {
        side_ = turn < 0.0 ? -1 : 1;
    }
    const double size = std::clamp(std::abs(turn), limits_.min_step_rad, limits_.max_step_rad);
    hold(field_.rotated(side_ * size), time_s);
    return field_;
}

}  // namespace microsteer::control
