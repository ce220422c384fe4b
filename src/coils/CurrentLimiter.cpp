#include "microsteer/coils/CurrentLimiter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace microsteer::coils {

CurrentLimiter::CurrentLimiter(const CoilCurrents_A& max_abs_A) : max_abs_A_(max_abs_A) {
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        if (!std::isfinite(max_abs_A[k]) || !(max_abs_A[k] > 0.0))
            throw std::invalid_argument("current limit of coil " + std::to_string(k) +
                                        " must be a finite number above 0 A");
    }
}

LimitedCurrents CurrentLimiter::limit(const CoilCurrents_A& requested_A) const {
    LimitedCurrents out;
    double scale = 1.0;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const double magnitude = std::abs(requested_A[k]);
        if (!std::isfinite(magnitude)) {
            out.scale = 0.0;
            out.limited = true;
            return out;  // currents_A is all zeros
        }
        // limit / |i| (not |i| / limit): the factor must shrink the request, never grow it.
        if (magnitude > max_abs_A_[k])
            scale = std::min(scale, max_abs_A_[k] / magnitude);
    }
    if (scale >= 1.0) {
        out.currents_A = requested_A;
        return out;
    }
    // limit/|i| * i can round one ulp above the limit; step the factor down until the product
    // is within every limit (at most a few steps), so "never above the limit" holds exactly.
    bool within = false;
    for (int attempt = 0; attempt < 8 && !within; ++attempt) {
        within = true;
        for (std::size_t k = 0; k < kCoilCount; ++k) {
            out.currents_A[k] = requested_A[k] * scale;
            within = within && std::abs(out.currents_A[k]) <= max_abs_A_[k];
        }
        if (!within)
            scale = std::nextafter(scale, 0.0);
    }
    if (!within) {
        // Unreachable with IEEE doubles; if it ever were, zero is the safe answer.
        out.currents_A = CoilCurrents_A{};
        scale = 0.0;
    }
    out.scale = scale;
    out.limited = true;
    return out;
}

}  // namespace microsteer::coils
