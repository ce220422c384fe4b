#include "microsteer/sim/BeadProfile.h"

#include <algorithm>
#include <cmath>

namespace microsteer::sim {

namespace {

// In focus a 4.7 um polystyrene/silica bead in bright field is a dark disc (light refracted
// out of the objective's aperture) with a bright diffraction ring just outside its edge.
constexpr double kBodyDepth = 0.55;          // the disc transmits 45 %
constexpr double kHaloGain = 0.22;           // the ring is 22 % brighter than the background
constexpr double kHaloOffset_um = 0.35;      // ring centre outside the edge (plus the blur)
constexpr double kHaloWidth_um = 0.30;       // ring 1-sigma half width (plus the blur)
constexpr double kEdgeSigma_um = 0.20;       // optical blur of the edge in focus (~0.6 px)
constexpr double kDefocusBlur = 0.30;        // extra edge blur per um of defocus
constexpr double kDefocusContrast_um = 3.0;  // contrast halves at this defocus

}  // namespace

BeadLook beadLookAtDefocus(double radius_um, double defocus_um, double um_per_px) {
    BeadLook look;
    look.radius_px = radius_um / um_per_px;
    look.edge_sigma_px = std::hypot(kEdgeSigma_um, kDefocusBlur * defocus_um) / um_per_px;
    const double z = defocus_um / kDefocusContrast_um;
    look.contrast = 1.0 / (1.0 + z * z);
    look.halo_offset_px = kHaloOffset_um / um_per_px;
    look.halo_width_px = kHaloWidth_um / um_per_px;
    return look;
}

void multiplyBead(FloatImageView image, PixelVec c, const BeadLook& look) {
    const double a = look.radius_px;
    const double s = look.edge_sigma_px;
    const double halo_r = a + look.halo_offset_px + s;
    const double halo_w = look.halo_width_px + s;
    const double reach = halo_r + 4.0 * halo_w;
    const int c0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
    const int c1 = std::min(image.width_px - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int r0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
    const int r1 = std::min(image.height_px - 1, static_cast<int>(std::ceil(c.y + reach)));
    if (c0 > c1 || r0 > r1) {
        return;  // out of view
    }
    const double depth = kBodyDepth * look.contrast;
    const double halo_gain = kHaloGain * look.contrast;
    const double inv_edge = 1.0 / (std::sqrt(2.0) * s);
    const double inv_halo = 1.0 / halo_w;
    const bool janus = look.cap_contrast > 0.0;
    const double cap_x = std::cos(look.cap_angle_rad);
    const double cap_y = std::sin(look.cap_angle_rad);
    const double cap_sharpness = 3.0 / a;  // the cap boundary spans about a third of a radius
    const double inv_cap_rim = 1.0 / (std::sqrt(2.0) * 0.15 * a);
    const double cap_depth = look.cap_contrast * look.contrast;

    for (int row = r0; row <= r1; ++row) {
        float* line = image.data + static_cast<std::size_t>(row) * image.width_px;
        const double dy = row - c.y;
        for (int col = c0; col <= c1; ++col) {
            const double dx = col - c.x;
            const double rho = std::sqrt(dx * dx + dy * dy);
            if (rho > reach) {
                continue;
            }
            const double body = 0.5 * std::erfc((rho - a) * inv_edge);
            const double u = (rho - halo_r) * inv_halo;
            double t = 1.0 - depth * body + halo_gain * std::exp(-0.5 * u * u);
            if (janus) {
                const double side =
                    0.5 * (1.0 + std::tanh((dx * cap_x + dy * cap_y) * cap_sharpness));
                // The cap shows where the bead transmits, i.e. inside the rim, which is dark
                // anyway; keeping it off the rim keeps the edge symmetric for trackers.
                const double inner = 0.5 * std::erfc((rho - 0.8 * a) * inv_cap_rim);
                t *= 1.0 - cap_depth * inner * side;
            }
            line[col] *= static_cast<float>(t);
        }
    }
}

}  // namespace microsteer::sim
