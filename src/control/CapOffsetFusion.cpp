#include "microsteer/control/CapOffsetFusion.h"

#include <algorithm>
#include <cmath>

namespace microsteer::control {

double rayleighUniformProbability(int n, double mean_resultant_length) {
    if (n <= 0) {
        return 1.0;
    }
    const double nn = static_cast<double>(n);
    const double r = std::clamp(mean_resultant_length, 0.0, 1.0) * nn;
    const double p =
        std::exp(std::sqrt(1.0 + 4.0 * nn + 4.0 * (nn * nn - r * r)) - (1.0 + 2.0 * nn));
    return std::clamp(p, 0.0, 1.0);
}

CapOffsetFusion::CapOffsetFusion(CapOffsetFusionSettings s) : s_(s), samples_(s.capacity) {}

void CapOffsetFusion::reset() {
    samples_.clear();
    n_ = 0;
    estimate_rad_ = 0.0;
    resultant_ = 0.0;
}

void CapOffsetFusion::addSample(double time_s, double sample_rad) {
    if (!std::isfinite(time_s) || !std::isfinite(sample_rad)) {
        return;
    }
    samples_.push({time_s, sample_rad});
    recompute(time_s);
}

double CapOffsetFusion::confidence() const {
    return 1.0 - rayleighUniformProbability(n_, resultant_);
}

void CapOffsetFusion::recompute(double now_s) {
    // Axes are averaged as doubled angles (alpha and alpha + 180 deg fold onto one), then
    // halved; the test is then one of the doubled angles, which are uniform for no preference.
    const double fold = s_.axial ? 2.0 : 1.0;
    double c = 0.0;
    double s = 0.0;
    int n = 0;
    for (std::size_t i = samples_.size(); i-- > 0;) {
        const Sample& x = samples_[i];
        if (now_s - x.time_s > s_.window_s) {
            break;
        }
        c += std::cos(fold * x.angle_rad);
        s += std::sin(fold * x.angle_rad);
        ++n;
    }
    n_ = n;
    resultant_ = n > 0 ? std::min(1.0, std::hypot(c, s) / n) : 0.0;
    estimate_rad_ = n > 0 ? std::atan2(s, c) / fold : 0.0;
}

}  // namespace microsteer::control
