#include "microsteer/vision/detector/CapEstimator.h"

#include <algorithm>
#include <cmath>

namespace microsteer::vision {

CapMeasurement measureCap(const CapEstimatorInput& in) {
    // The same disc as the refiner's moments, so the direction is the one it always gave.
    const double r_mask = std::max(1.0, std::floor(0.5 * in.diameter_px));
    const double r_mask2 = r_mask * r_mask;
    const int y_lo = std::max(0, static_cast<int>(std::floor(in.centre_y - r_mask)));
    const int y_hi = std::min(in.height_px - 1, static_cast<int>(std::ceil(in.centre_y + r_mask)));
    const int x_lo = std::max(0, static_cast<int>(std::floor(in.centre_x - r_mask)));
    const int x_hi = std::min(in.width_px - 1, static_cast<int>(std::ceil(in.centre_x + r_mask)));
    double mass = 0.0;
    double mx = 0.0;
    double my = 0.0;
    double lever2 = 0.0;  // Σ r² over the pixels with signal: how pixel noise moves the centroid
    for (int y = y_lo; y <= y_hi; ++y) {
        for (int x = x_lo; x <= x_hi; ++x) {
            const double dx = x - in.centre_x;
            const double dy = y - in.centre_y;
            const double rr = dx * dx + dy * dy;
            if (rr > r_mask2)
                continue;
            const double v =
                std::max(0.0f, in.window[static_cast<std::size_t>(y * in.width_px + x)]);
            mass += v;
            mx += v * x;
            my += v * y;
            lever2 += v > 0 ? rr : 0.0;
        }
    }
    CapMeasurement m;
    if (!(mass > 0.0))
        return m;
    const Vec2 offset{in.centre_x - mx / mass, in.centre_y - my / mass};
    m.offset_px = offset.norm();
    const double radius = 0.5 * in.diameter_px;
    if (!(m.offset_px > in.min_offset_fraction * radius))
        return m;
    m.direction = offset.normalized();
    const double noise_px = in.noise_sigma * std::sqrt(0.5 * lever2) / mass;
    const double floor_px = in.offset_floor * radius;
    const double spread2 = noise_px * noise_px + floor_px * floor_px;
    if (!(spread2 > 0.0)) {
        m.confidence = 1.0;  // noise-free and no floor: any offset is real
        return m;
    }
    m.confidence = 1.0 - std::exp(-0.5 * m.offset_px * m.offset_px / spread2);
    return m;
}

}  // namespace microsteer::vision
