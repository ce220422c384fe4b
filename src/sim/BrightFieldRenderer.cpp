#include "microsteer/sim/BrightFieldRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "DeriveSeed.h"
#include "microsteer/core/Angles.h"

namespace microsteer::sim {

namespace {

// Bead look (fractions of the local illumination). In focus a 4.7 um polystyrene/silica bead
// in bright field is a dark disc (light refracted out of the objective's aperture) with a
// bright diffraction ring just outside its edge; see docs/simulation.md.
constexpr double kBodyDepth = 0.55;          // the disc transmits 45 %
constexpr double kHaloGain = 0.22;           // the ring is 22 % brighter than the background
constexpr double kHaloOffset_um = 0.35;      // ring centre outside the edge (plus the blur)
constexpr double kHaloWidth_um = 0.30;       // ring 1-sigma half width (plus the blur)
constexpr double kEdgeSigma_um = 0.20;       // optical blur of the edge in focus (~0.6 px)
constexpr double kDefocusBlur = 0.30;        // extra edge blur per um of defocus
constexpr double kDefocusContrast_um = 3.0;  // contrast halves at this defocus
constexpr double kDebrisDepth = 0.35;
constexpr int kNoiseTableSize = 1 << 20;   // 1 MiB of int8 normals: stays in cache
constexpr float kNoiseTableScale = 16.0f;  // int8 value = 16 * N(0,1), clipped at 7.9 sigma

}  // namespace

BrightFieldRenderer::BrightFieldRenderer(const SimulationSettings& settings)
    : width_px_(settings.width_px)
    , height_px_(settings.height_px)
    , geometry_(settings.imageToLab())
    , noise_scale_(settings.noise_scale)
    , cap_contrast_(settings.cap_contrast)
    , rng_(deriveSeed(settings.seed, SeedStream::Noise)) {
    const double blur_um = std::hypot(kEdgeSigma_um, kDefocusBlur * settings.defocus_um);
    edge_sigma_px_ = geometry_.toPixels(blur_um);
    const double z = settings.defocus_um / kDefocusContrast_um;
    contrast_ = 1.0 / (1.0 + z * z);

    // Shot noise variance is proportional to the signal; set so that the background shows
    // shot_noise_DN_at_background rms.
    const double s2 = settings.noise_scale * settings.noise_scale;
    noise_variance_per_DN_ =
        static_cast<float>(s2 * settings.shot_noise_DN_at_background *
                           settings.shot_noise_DN_at_background / settings.background_DN);
    noise_variance_floor_ =
        static_cast<float>(s2 * settings.read_noise_DN * settings.read_noise_DN);

    // Köhler illumination is never perfectly flat: a smooth radial fall-off (vignetting) and
    // a gentle left-to-right ramp (a slightly tilted lamp).
    const std::size_t n = static_cast<std::size_t>(width_px_) * height_px_;
    illumination_.resize(n);
    work_.resize(n);
    const double cx = (width_px_ - 1) / 2.0;
    const double cy = (height_px_ - 1) / 2.0;
    const double r2_corner = cx * cx + cy * cy;
    for (int row = 0; row < height_px_; ++row) {
        for (int col = 0; col < width_px_; ++col) {
            const double dx = col - cx;
            const double dy = row - cy;
            const double v = 1.0 - settings.vignetting * (dx * dx + dy * dy) / r2_corner;
            const double g = 1.0 + settings.illumination_gradient * (dx / width_px_);
            illumination_[static_cast<std::size_t>(row) * width_px_ + col] = static_cast<float>(
                settings.background_DN * v * g / (1.0 - settings.vignetting / 3.0));
        }
    }

    if (settings.noise_scale > 0.0) {
        noise_table_.resize(static_cast<std::size_t>(kNoiseTableSize) + width_px_);
        std::normal_distribution<float> normal(0.0f, kNoiseTableScale);
        for (std::int8_t& v : noise_table_) {
            v = static_cast<std::int8_t>(std::clamp(std::lround(normal(rng_)), -127L, 127L));
        }
    }
}

float BrightFieldRenderer::illumination_DN(int column, int row) const {
    return illumination_[static_cast<std::size_t>(row) * width_px_ + column];
}

void BrightFieldRenderer::render(const GroundTruth& truth, cv::Mat& out) {
    std::memcpy(work_.data(), illumination_.data(), work_.size() * sizeof(float));
    for (const ParticleTruth& p : truth.particles) {
        if (p.kind == ParticleKind::Debris) {
            drawDebris(p);
        } else {
            drawBead(p);
        }
    }
    finish(out);
}

void BrightFieldRenderer::drawBead(const ParticleTruth& particle) {
    const PixelVec c = geometry_.toPixels(particle.position_um);
    const double a = geometry_.toPixels(particle.radius_um);
    const double s = edge_sigma_px_;
    const double halo_r = a + geometry_.toPixels(kHaloOffset_um) + s;
    const double halo_w = geometry_.toPixels(kHaloWidth_um) + s;
    const double reach = halo_r + 4.0 * halo_w;
    const int c0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
    const int c1 = std::min(width_px_ - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int r0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
    const int r1 = std::min(height_px_ - 1, static_cast<int>(std::ceil(c.y + reach)));
    if (c0 > c1 || r0 > r1) {
        return;  // out of view
    }
    const double depth = kBodyDepth * contrast_;
    const double halo_gain = kHaloGain * contrast_;
    const double inv_edge = 1.0 / (std::sqrt(2.0) * s);
    const double inv_halo = 1.0 / halo_w;
    // The cap faces away from the propulsion direction (a Pt cap pushes the bead ahead of
    // it). Image angle = -lab angle (y down).
    const bool janus = particle.kind != ParticleKind::PassiveBead && cap_contrast_ > 0.0;
    const double cap_angle = ImageToLab::labAngleToImageAngle_rad(particle.heading_rad) + kPi;
    const double cap_x = std::cos(cap_angle);
    const double cap_y = std::sin(cap_angle);
    const double cap_sharpness = 3.0 / a;  // the cap boundary spans about a third of a radius
    const double inv_cap_rim = 1.0 / (std::sqrt(2.0) * 0.15 * a);

    for (int row = r0; row <= r1; ++row) {
        float* line = work_.data() + static_cast<std::size_t>(row) * width_px_;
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
                t *= 1.0 - cap_contrast_ * contrast_ * inner * side;
            }
            line[col] *= static_cast<float>(t);
        }
    }
}

void BrightFieldRenderer::drawDebris(const ParticleTruth& particle) {
    // Debris: a soft, elongated grey smudge without halo, oriented by its "heading".
    const PixelVec c = geometry_.toPixels(particle.position_um);
    const double a = geometry_.toPixels(particle.radius_um);
    const double sx = 0.7 * a + edge_sigma_px_;
    const double sy = 0.4 * a + edge_sigma_px_;
    const double reach = 3.5 * sx;
    const int c0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
    const int c1 = std::min(width_px_ - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int r0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
    const int r1 = std::min(height_px_ - 1, static_cast<int>(std::ceil(c.y + reach)));
    const double angle = ImageToLab::labAngleToImageAngle_rad(particle.heading_rad);
    const double ca = std::cos(angle);
    const double sa = std::sin(angle);
    const double depth = kDebrisDepth * contrast_;
    for (int row = r0; row <= r1; ++row) {
        float* line = work_.data() + static_cast<std::size_t>(row) * width_px_;
        const double dy = row - c.y;
        for (int col = c0; col <= c1; ++col) {
            const double dx = col - c.x;
            const double u = (dx * ca + dy * sa) / sx;
            const double v = (-dx * sa + dy * ca) / sy;
            line[col] *= static_cast<float>(1.0 - depth * std::exp(-0.5 * (u * u + v * v)));
        }
    }
}

void BrightFieldRenderer::finish(cv::Mat& out) {
    if (out.rows != height_px_ || out.cols != width_px_ || out.type() != CV_8UC1 ||
        !out.isContinuous()) {
        out.create(height_px_, width_px_, CV_8UC1);
    }
    const bool noisy = !noise_table_.empty();
    std::uniform_int_distribution<int> offset(0, kNoiseTableSize - 1);
    const float a = noise_variance_per_DN_;
    const float b = noise_variance_floor_;
    const float inv_scale = 1.0f / kNoiseTableScale;
    for (int row = 0; row < height_px_; ++row) {
        const float* in = work_.data() + static_cast<std::size_t>(row) * width_px_;
        std::uint8_t* dst = out.ptr<std::uint8_t>(row);
        if (noisy) {
            // A fresh random offset per row: consecutive frames never share a noise pattern.
            const std::int8_t* n = noise_table_.data() + offset(rng_);
            for (int col = 0; col < width_px_; ++col) {
                const float v = in[col];
                const float sigma = std::sqrt(a * v + b) * inv_scale;
                const float x = v + sigma * static_cast<float>(n[col]) + 0.5f;
                dst[col] = static_cast<std::uint8_t>(std::clamp(x, 0.0f, 255.0f));
            }
        } else {
            for (int col = 0; col < width_px_; ++col) {
                const float x = in[col] + 0.5f;
                dst[col] = static_cast<std::uint8_t>(std::clamp(x, 0.0f, 255.0f));
            }
        }
    }
}

}  // namespace microsteer::sim
