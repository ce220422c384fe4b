#include "StaticScene.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace microsteer::sim {

namespace {

// The mottle is drawn on a coarse grid (this many grid cells per correlation length) and
// interpolated up: a smooth field needs no full-resolution blur.
constexpr double kMottleCellsPerScale = 4.0;
// Beads out of focus: the bright ring moves outwards as the defocused cone of light widens,
// by about the tangent of the condenser's half-angle per um of defocus (NA ~0.25).
constexpr double kRingGrowthPerDefocus = 0.25;
constexpr double kMinOutOfFocus_um = 3.0;

// Multiplies a unit-rms smooth random field, scaled by `relative_rms`, into the image.
void multiplyMottle(FloatImageView image, double relative_rms, double scale_px,
                    std::mt19937_64& rng) {
    const double cell_px = std::max(1.0, scale_px / kMottleCellsPerScale);
    const int cols = static_cast<int>(std::ceil(image.width_px / cell_px)) + 1;
    const int rows = static_cast<int>(std::ceil(image.height_px / cell_px)) + 1;
    cv::Mat coarse(rows, cols, CV_32F);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            coarse.at<float>(r, c) = normal(rng);
        }
    }
    cv::GaussianBlur(coarse, coarse, cv::Size(0, 0), kMottleCellsPerScale / 2.0, 0.0,
                     cv::BORDER_REFLECT);
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(coarse, mean, stddev);
    coarse = (coarse - mean[0]) * (relative_rms / std::max(stddev[0], 1e-12));
    cv::Mat fine;
    cv::resize(coarse, fine, cv::Size(image.width_px, image.height_px), 0.0, 0.0, cv::INTER_CUBIC);
    for (int r = 0; r < image.height_px; ++r) {
        float* line = image.data + static_cast<std::size_t>(r) * image.width_px;
        const float* m = fine.ptr<float>(r);
        for (int c = 0; c < image.width_px; ++c) {
            line[c] *= 1.0f + m[c];
        }
    }
}

// A speck: a Gaussian spot, mostly dark (absorbing dirt), sometimes bright (a scratch or a
// refracting fragment).
void multiplySpeck(FloatImageView image, PixelVec c, double sigma_px, double gain) {
    const double reach = 3.5 * sigma_px;
    const int c0 = std::max(0, static_cast<int>(std::floor(c.x - reach)));
    const int c1 = std::min(image.width_px - 1, static_cast<int>(std::ceil(c.x + reach)));
    const int r0 = std::max(0, static_cast<int>(std::floor(c.y - reach)));
    const int r1 = std::min(image.height_px - 1, static_cast<int>(std::ceil(c.y + reach)));
    const double inv_2s2 = 1.0 / (2.0 * sigma_px * sigma_px);
    for (int row = r0; row <= r1; ++row) {
        float* line = image.data + static_cast<std::size_t>(row) * image.width_px;
        for (int col = c0; col <= c1; ++col) {
            const double d2 = (col - c.x) * (col - c.x) + (row - c.y) * (row - c.y);
            line[col] *= static_cast<float>(1.0 + gain * std::exp(-d2 * inv_2s2));
        }
    }
}

}  // namespace

void applyStaticScene(const SimulationSettings& s, std::uint64_t seed, FloatImageView image) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto anywhere = [&] {
        return PixelVec{unit(rng) * (image.width_px - 1), unit(rng) * (image.height_px - 1)};
    };
    if (s.illumination_mottle > 0.0) {
        multiplyMottle(image, s.illumination_mottle, s.illumination_mottle_scale_um / s.um_per_px,
                       rng);
    }
    for (int i = 0; i < s.speck_count; ++i) {
        const PixelVec c = anywhere();
        const double sigma_px = (0.3 + 0.7 * unit(rng)) / s.um_per_px;
        const bool bright = unit(rng) < 0.3;
        const double gain = bright ? 0.05 + 0.15 * unit(rng) : -(0.1 + 0.3 * unit(rng));
        multiplySpeck(image, c, sigma_px, gain);
    }
    for (int i = 0; i < s.out_of_focus_count; ++i) {
        const PixelVec c = anywhere();
        const double dz =
            kMinOutOfFocus_um + (s.out_of_focus_max_um - kMinOutOfFocus_um) * unit(rng);
        BeadLook look = beadLookAtDefocus(s.bead_radius_um, dz, s.um_per_px);
        look.halo_offset_px += kRingGrowthPerDefocus * dz / s.um_per_px;
        multiplyBead(image, c, look);
    }
    for (int i = 0; i < s.stuck_bead_count; ++i) {
        const PixelVec c = anywhere();
        multiplyBead(image, c, beadLookAtDefocus(s.bead_radius_um, s.defocus_um, s.um_per_px));
    }
}

}  // namespace microsteer::sim
