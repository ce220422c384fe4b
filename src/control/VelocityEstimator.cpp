#include "microsteer/control/VelocityEstimator.h"

#include <algorithm>
#include <cmath>
#include <optional>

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

    // With one step there is no scatter to measure: report no SNR rather than an infinite one.
    if (count < 3) {
        return e;
    }
    e.noise_um_s =
        std::sqrt(meanVariance(k0 + static_cast<std::size_t>(count - 1), k0, e.velocity_um_s));
    const double speed = e.velocity_um_s.norm();
    e.heading_snr = e.noise_um_s > 0.0 ? speed / e.noise_um_s : 1e9;
    return e;
}

// A step's displacement is d_i = v dt_i + b_i + e_{i+1} - e_i: b the Brownian (and
// rotational) part, independent between steps, and e the tracker's position error, which
// telescopes away in the window's sum. Independent steps take Var(sum d) = n Var(d), which
// counts the position error n times instead of twice; a fast camera's short steps are mostly
// position error, so its windows came out too noisy by about sqrt(n) (docs/performance.md,
// "Frame rate"). The covariance model keeps the lag-1 term the telescoping leaves:
// Var(sum d) = n g0 + 2 (n-1) g1 (the covariance-based estimator of Vestergaard, Blainey and
// Flyvbjerg, Phys. Rev. E 89, 022726, 2014, applied to the mean instead of the diffusion
// coefficient). The residuals about the window's own mean bias A + 2B by the factor
// 1 - 1/n - 2(n-1)/n^2 (exact for white steps, and zero bias for pure position error).
double VelocityEstimator::meanVariance(std::size_t oldest, std::size_t newest,
                                       LabVec_um mean_um_s) const {
    double sum_sq = 0.0;       // independent steps: sum of dt-weighted squared velocity errors
    double residual_sq = 0.0;  // covariance: A, the residual displacements' sum of squares
    double lag_one = 0.0;      // B, the sum of neighbouring residuals' products
    std::optional<LabVec_um> previous_residual_um;
    for (std::size_t i = oldest; i > newest; --i) {
        const Sample& a = history_.fromBack(i);
        const Sample& b = history_.fromBack(i - 1);
        const double dt = b.time_s - a.time_s;
        if (!(dt > 0.0)) {
            previous_residual_um.reset();
            continue;
        }
        // Each step's velocity error scales with 1/sqrt(dt) for Brownian steps; weigh it
        // back to the mean step so uneven frame intervals do not inflate the scatter.
        const LabVec_um step_error_um_s = (b.position_um - a.position_um) / dt - mean_um_s;
        sum_sq += step_error_um_s.squaredNorm() * dt;
        const LabVec_um residual_um = step_error_um_s * dt;
        residual_sq += residual_um.squaredNorm();
        if (previous_residual_um)
            lag_one += residual_um.dot(*previous_residual_um);
        previous_residual_um = residual_um;
    }
    const double steps = static_cast<double>(oldest - newest);
    const double span_s = history_.fromBack(newest).time_s - history_.fromBack(oldest).time_s;
    const double mean_dt = span_s / steps;
    // Per-component variance of one step's velocity, then of the mean over all steps.
    const double independent = sum_sq / mean_dt / (2.0 * (steps - 1.0)) / steps;
    if (noise_model_ != VelocityNoiseModel::Covariance || steps < kMinCovarianceSteps)
        return independent;
    const double bias = 1.0 - 1.0 / steps - 2.0 * (steps - 1.0) / (steps * steps);
    const double sum_variance_um2 = (residual_sq + 2.0 * lag_one) / 2.0 / bias;
    // One step's variance is the least the sum can have: all of it position error (a lag-1
    // correlation of -1/2). Not capped above: the estimate is unbiased only if both of its
    // tails are kept, and an underestimated noise is an overconfident heading.
    const double one_step_um2 = residual_sq / (2.0 * (steps - 1.0));
    return std::max(sum_variance_um2, one_step_um2) / (span_s * span_s);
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
