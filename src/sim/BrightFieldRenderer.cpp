#include "microsteer/sim/BrightFieldRenderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "DeriveSeed.h"
#include "StaticScene.h"
#include "microsteer/core/Angles.h"
#include "microsteer/sim/BeadProfile.h"

namespace microsteer::sim {

namespace {

// Debris (world particles stuck to the glass) keeps its own look: the blur and contrast of
// the beads at the same defocus, a 35 % deep smudge.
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
    , response_(cameraResponse(settings))
    , rng_(deriveSeed(settings.seed, SeedStream::Noise)) {
    bead_look_ =
        beadLookAtDefocus(settings.bead_radius_um, settings.defocus_um, settings.um_per_px);
    edge_sigma_px_ = bead_look_.edge_sigma_px;
    contrast_ = bead_look_.contrast;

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
    applyStaticScene(settings, deriveSeed(settings.seed, SeedStream::StaticScene),
                     FloatImageView{illumination_.data(), width_px_, height_px_});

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
    BeadLook look = bead_look_;
    look.radius_px = geometry_.toPixels(particle.radius_um);
    // The cap faces away from the propulsion direction (a Pt cap pushes the bead ahead of
    // it). Image angle = -lab angle (y down).
    if (particle.kind != ParticleKind::PassiveBead) {
        look.cap_contrast = cap_contrast_;
        look.cap_angle_rad = ImageToLab::labAngleToImageAngle_rad(particle.heading_rad) + kPi;
    }
    multiplyBead(FloatImageView{work_.data(), width_px_, height_px_},
                 geometry_.toPixels(particle.position_um), look);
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
    const int type = response_.bit_depth > 8 ? CV_16UC1 : CV_8UC1;
    if (out.rows != height_px_ || out.cols != width_px_ || out.type() != type ||
        !out.isContinuous()) {
        out.create(height_px_, width_px_, type);
    }
    if (type == CV_16UC1) {
        finishRows<std::uint16_t>(out);
    } else {
        finishRows<std::uint8_t>(out);
    }
}

template <class Pixel>
void BrightFieldRenderer::finishRows(cv::Mat& out) {
    const bool noisy = !noise_table_.empty();
    std::uniform_int_distribution<int> offset(0, kNoiseTableSize - 1);
    // In output units: value = gain * DN, noise variance = a * DN + b.
    const float gain = response_.output_per_DN;
    const float a = response_.variance_per_DN;
    const float b = response_.variance_floor;
    const float top = response_.max_value;
    const float inv_scale = 1.0f / kNoiseTableScale;
    for (int row = 0; row < height_px_; ++row) {
        const float* in = work_.data() + static_cast<std::size_t>(row) * width_px_;
        Pixel* dst = out.ptr<Pixel>(row);
        if (noisy) {
            // A fresh random offset per row: consecutive frames never share a noise pattern.
            const std::int8_t* n = noise_table_.data() + offset(rng_);
            for (int col = 0; col < width_px_; ++col) {
                const float v = in[col];
                const float sigma = std::sqrt(a * v + b) * inv_scale;
                const float x = gain * v + sigma * static_cast<float>(n[col]) + 0.5f;
                dst[col] = static_cast<Pixel>(std::clamp(x, 0.0f, top));
            }
        } else {
            for (int col = 0; col < width_px_; ++col) {
                const float x = gain * in[col] + 0.5f;
                dst[col] = static_cast<Pixel>(std::clamp(x, 0.0f, top));
            }
        }
    }
}

}  // namespace microsteer::sim
