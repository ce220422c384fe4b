#include "microsteer/coils/SlewRateLimiter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace microsteer::coils {

SlewRateLimiter::SlewRateLimiter(double max_slew_A_per_s) : max_slew_A_per_s_(max_slew_A_per_s) {
    if (!std::isfinite(max_slew_A_per_s) || !(max_slew_A_per_s > 0.0))
        throw std::invalid_argument("slew-rate limit must be a finite number above 0 A/s");
}

SlewedCurrents SlewRateLimiter::step(const CoilCurrents_A& target_A,
                                     std::chrono::steady_clock::duration dt) {
    bool finite = true;
    for (double v : target_A)
        finite = finite && std::isfinite(v);
    const CoilCurrents_A target = finite ? target_A : CoilCurrents_A{};

    CoilCurrents_A delta{};
    double largest_A = 0.0;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        delta[k] = target[k] - current_A_[k];
        largest_A = std::max(largest_A, std::abs(delta[k]));
    }
    SlewedCurrents out;
    if (largest_A == 0.0) {
        out.currents_A = current_A_;
        out.limited = !finite;
        return out;
    }
    const double dt_s = std::chrono::duration<double>(dt).count();
    const double allowed_A = dt_s > 0.0 ? max_slew_A_per_s_ * dt_s : 0.0;
    if (allowed_A >= largest_A) {
        current_A_ = target;  // exact: no rounding left over from current + delta
        out.currents_A = current_A_;
        out.limited = !finite;
        return out;
    }
    // allowed/largest (never largest/allowed): the fraction of the step, below 1 here. The rate
    // then holds up to the rounding of the currents themselves (~1e-16 A), which no amplifier
    // can resolve; the absolute limit, which matters for safety, is enforced exactly by
    // CurrentLimiter.
    const double fraction = allowed_A / largest_A;
    for (std::size_t k = 0; k < kCoilCount; ++k)
        current_A_[k] += fraction * delta[k];
    out.currents_A = current_A_;
    out.step_fraction = fraction;
    out.limited = true;
    return out;
}

const CoilCurrents_A& SlewRateLimiter::stop() {
    current_A_ = CoilCurrents_A{};
    return current_A_;
}

}  // namespace microsteer::coils
