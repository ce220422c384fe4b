#include "microsteer/control/OffsetEstimator.h"

#include <algorithm>
#include <cmath>

#include "microsteer/core/Angles.h"

namespace microsteer::control {

OffsetEstimator::OffsetEstimator(OffsetEstimatorSettings s)
    : s_(s), fields_(s.capacity), samples_(s.capacity) {}

void OffsetEstimator::reset() {
    fields_.clear();
    samples_.clear();
    have_reference_ = false;
    last_change_s_ = -1e300;
    settled_from_s_ = -1e300;
    has_estimate_ = false;
    estimate_rad_ = 0.0;
    confidence_ = 0.0;
    consecutive_outliers_ = 0;
}

void OffsetEstimator::forgetSamples() {
    samples_.clear();
    has_estimate_ = false;
    estimate_rad_ = 0.0;
    confidence_ = 0.0;
    consecutive_outliers_ = 0;
}

void OffsetEstimator::setSettings(const OffsetEstimatorSettings& s) {
    // Capacity is fixed at construction: the buffers never reallocate.
    const std::size_t capacity = s_.capacity;
    s_ = s;
    s_.capacity = capacity;
}

double OffsetEstimator::settleFor_s(double turn_rad) const {
    constexpr double kTolerance = 2.5 * kPi / 180.0;  // half of the 5 deg tolerance
    const double turn = std::clamp(std::abs(turn_rad), 2.0 * kTolerance, degToRad(175.0));
    const double scale = std::log(std::tan(turn / 2.0) / std::tan(kTolerance)) /
                         std::log(1.0 / std::tan(kTolerance));
    return std::max(s_.settle_s, s_.alignment_90deg_s * scale);
}

void OffsetEstimator::noteField(double time_s, Vec2 field_direction, bool field_on) {
    fields_.push({time_s, field_direction, field_on});
    if (!field_on) {
        have_reference_ = false;
        last_change_s_ = time_s;
        settled_from_s_ = std::max(settled_from_s_, time_s + s_.settle_s);
        return;
    }
    if (!have_reference_) {
        // Switched on: the heading is unknown, so the turn is too. The short settle gets a
        // first (rough) estimate quickly; outlier rejection and the window refine it.
        have_reference_ = true;
        reference_direction_ = field_direction;
        anchor_direction_ = field_direction;
        last_change_s_ = time_s;
        settled_from_s_ = std::max(settled_from_s_, time_s + s_.settle_s);
        return;
    }
    auto angleBetween = [](Vec2 a, Vec2 b) { return std::atan2(a.cross(b), a.dot(b)); };
    if (std::abs(angleBetween(reference_direction_, field_direction)) >
        s_.field_change_threshold_rad) {
        if (time_s >= settled_from_s_) {
            anchor_direction_ = reference_direction_;
        }
        // While the estimate is still rough, the big corrections it causes are followed
        // by the short settle: slightly biased samples beat a rough estimate, and waiting
        // would leave the robot off course longer.
        const bool confident = has_estimate_ && confidence_ > 0.5;
        const double turn = angleBetween(anchor_direction_, field_direction);
        settled_from_s_ =
            std::max(settled_from_s_, time_s + (confident ? settleFor_s(turn) : s_.settle_s));
        reference_direction_ = field_direction;
        last_change_s_ = time_s;
    }
}

void OffsetEstimator::correctLastField(Vec2 field_direction, bool field_on) {
    if (fields_.empty()) {
        return;
    }
    FieldRecord& r = fields_.back();
    r.direction = field_direction;
    r.on = field_on;
}

bool OffsetEstimator::meanFieldDirection(double from_s, double to_s, Vec2& out) const {
    // The motion over [from, to] answers to the fields set before each instant: include the
    // record in force at `from` (the newest one at or before it) and all set inside.
    Vec2 sum{};
    bool any = false;
    for (std::size_t i = fields_.size(); i-- > 0;) {
        const FieldRecord& r = fields_[i];
        if (r.time_s >= to_s) {
            continue;
        }
        if (!r.on) {
            return false;
        }
        sum += r.direction;
        any = true;
        if (r.time_s <= from_s) {
            break;
        }
    }
    if (!any || sum.squaredNorm() <= 0.0) {
        return false;
    }
    out = sum.normalized();
    return true;
}

bool OffsetEstimator::addSample(double start_time_s, double end_time_s, LabVec_um velocity_um_s,
                                double heading_snr) {
    const double speed = velocity_um_s.norm();
    if (speed < s_.min_speed_um_s || heading_snr < s_.min_sample_snr) {
        return false;
    }
    if (start_time_s < settled_from_s_) {
        return false;
    }
    Vec2 field{};
    if (!meanFieldDirection(start_time_s, end_time_s, field)) {
        return false;
    }
    const double angle = wrapAngle_rad(field.angle_rad() - velocity_um_s.angle_rad());
    if (has_estimate_ && confidence_ > 0.5 &&
        std::abs(angularDistance(angle, estimate_rad_)) > s_.outlier_threshold_rad) {
        if (++consecutive_outliers_ > s_.max_consecutive_outliers) {
            // Persistent disagreement: the offset changed (or the estimate was wrong).
            // Start again from the evidence of now.
            samples_.clear();
            has_estimate_ = false;
            confidence_ = 0.0;
            consecutive_outliers_ = 0;
        }
        return false;
    }
    consecutive_outliers_ = 0;
    samples_.push({end_time_s, angle, speed});
    recompute(end_time_s);
    return true;
}

double OffsetEstimator::angularDistance(double a_rad, double b_rad) const {
    // As axes, alpha and alpha + 180 deg are the same offset.
    return s_.axial ? wrapAngle_rad(2.0 * (a_rad - b_rad)) / 2.0 : wrapAngle_rad(a_rad - b_rad);
}

void OffsetEstimator::recompute(double now_s) {
    // Axial samples are averaged as doubled angles (the mean of axes), then halved.
    const double fold = s_.axial ? 2.0 : 1.0;
    double c = 0.0;
    double s = 0.0;
    double w = 0.0;
    int n = 0;
    for (std::size_t i = samples_.size(); i-- > 0;) {
        const Sample& x = samples_[i];
        if (now_s - x.time_s > s_.window_s) {
            break;
        }
        c += x.weight * std::cos(fold * x.angle_rad);
        s += x.weight * std::sin(fold * x.angle_rad);
        w += x.weight;
        ++n;
    }
    if (n == 0 || w <= 0.0) {
        // Keep the last estimate (alpha does not change because we stopped looking) but
        // say we are unsure.
        confidence_ *= 0.5;
        return;
    }
    has_estimate_ = true;
    estimate_rad_ = std::atan2(s, c) / fold;
    const double resultant = std::hypot(c, s) / w;
    confidence_ = resultant * (1.0 - std::exp(-static_cast<double>(n) / s_.confidence_samples));
}

}  // namespace microsteer::control
