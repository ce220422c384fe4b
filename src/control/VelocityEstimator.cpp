#include "microsteer/control/VelocityEstimator.h"

#include <algorithm>
#include <cmath>

namespace microsteer::control {

VelocityEstimator::VelocityEstimator(std::size_t capacity) : history_(capacity) {}

void VelocityEstimator::push(double time_s, LabVec_um position_um) {
    history_.push({time_s, position_um});
}

VelocityEstimate VelocityEstimator::lastN(int n) const {
    return lastNBefore(n, 0);
}

VelocityEstimate VelocityEstimator::lastNBefore(int n, int skip) const {
    VelocityEstimate e;
    skip = std::max(0, skip);
    const int count = std::min<int>(n, static_cast<int>(history_.size()) - skip);
    if (count < 2) {
        return e;
    }
    const auto k0 = static_cast<std::size_t>(skip);
    const Sample& first = history_.fromBack(k0 + static_cast<std::size_t>(count - 1));
    const Sample& last = history_.fromBack(k0);
    const double span_s = last.time_s - first.time_s;
    if (!(span_s > 0.0)) {
        return e;
    }
    e.valid = true;
    e.samples = count;
    e.start_time_s = first.time_s;
    e.end_time_s = last.time_s;
    e.velocity_um_s = (last.position_um - first.position_um) / span_s;

    // Scatter of the per-step velocities around the mean, per component. With one step
    // there is no scatter to measure: report no SNR rather than an infinite one.
    if (count < 3) {
        return e;
    }
    double sum_sq = 0.0;
    for (int i = count - 1; i >= 1; --i) {
        const Sample& a = history_.fromBack(k0 + static_cast<std::size_t>(i));
        const Sample& b = history_.fromBack(k0 + static_cast<std::size_t>(i - 1));
        const double dt = b.time_s - a.time_s;
        if (!(dt > 0.0)) {
            continue;
        }
        // Each step's velocity error scales with 1/sqrt(dt) for Brownian steps; weigh it
        // back to the mean step so uneven frame intervals do not inflate the scatter.
        const LabVec_um step_v = (b.position_um - a.position_um) / dt;
        const LabVec_um d = step_v - e.velocity_um_s;
        sum_sq += d.squaredNorm() * dt;
    }
    const double steps = static_cast<double>(count - 1);
    const double mean_dt = span_s / steps;
    // Per-component variance of one step's velocity, then of the mean over all steps.
    const double step_var = sum_sq / mean_dt / (2.0 * (steps - 1.0));
    e.noise_um_s = std::sqrt(step_var / steps);
    const double speed = e.velocity_um_s.norm();
    e.heading_snr = e.noise_um_s > 0.0 ? speed / e.noise_um_s : 1e9;
    return e;
}

VelocityEstimate VelocityEstimator::window(double window_s) const {
    if (history_.empty()) {
        return {};
    }
    return lastN(positionsWithin(window_s));
}

int VelocityEstimator::positionsWithin(double window_s) const {
    if (history_.empty()) {
        return 0;
    }
    const double newest = history_.back().time_s;
    int n = 1;
    while (n < static_cast<int>(history_.size()) &&
           newest - history_.fromBack(static_cast<std::size_t>(n)).time_s <= window_s + 1e-9) {
        ++n;
    }
    return n;
}

VelocityEstimate VelocityEstimator::adaptive(double target_snr, int n_min, int n_max) const {
    const int available = static_cast<int>(history_.size());
    const int hi = std::min(n_max, available);
    int n = std::max(3, n_min);
    if (n > hi) {
        return lastN(hi);
    }
    for (;;) {
        const VelocityEstimate e = lastN(n);
        if ((e.valid && e.heading_snr >= target_snr) || n >= hi) {
            return e.valid ? e : lastN(hi);
        }
        n = std::min(hi, n + std::max(1, n / 32));
    }
}

}  // namespace microsteer::control
