#include "microsteer/vision/detector/MaskedCentroidRefiner.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core/types.hpp>

namespace microsteer::vision {

namespace {

constexpr int kMaxRefineIterations = 10;
// The integer centre moves when the centroid is this far off (trackpy's SHIFT_THRESH): the
// final offset is then always under one pixel, as in trackpy.
constexpr double kShiftThreshold_px = 0.6;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

MaskedCentroidRefiner::MaskedCentroidRefiner(const DetectorSettings& settings,
                                             const DetectorGeometry& geometry)
    : diameter_px_(geometry.diameter_px)
    , min_diameter_px_(geometry.min_diameter_px)
    , max_diameter_px_(geometry.max_diameter_px)
    , min_mass_(settings.min_mass)
    , max_eccentricity_(settings.max_eccentricity) {
    mask_r_px_ = std::max(1, static_cast<int>(std::floor(0.5 * diameter_px_)));
    const int r = mask_r_px_;
    const int side = 2 * r + 1;
    mask_half_width_.resize(static_cast<std::size_t>(side));
    mask_cos2_.assign(static_cast<std::size_t>(side * side), 0.0f);
    mask_sin2_.assign(static_cast<std::size_t>(side * side), 0.0f);
    for (int dy = -r; dy <= r; ++dy) {
        mask_half_width_[static_cast<std::size_t>(dy + r)] =
            static_cast<int>(std::floor(std::sqrt(static_cast<double>(r * r - dy * dy))));
        for (int dx = -r; dx <= r; ++dx) {
            const double rr = dx * dx + dy * dy;
            if (rr > 0.25) {
                const auto i = static_cast<std::size_t>((dy + r) * side + dx + r);
                mask_cos2_[i] = static_cast<float>((dx * dx - dy * dy) / rr);
                mask_sin2_[i] = static_cast<float>(2.0 * dx * dy / rr);
            }
        }
    }
}

MaskedCentroidRefiner::Sums MaskedCentroidRefiner::sumsAround(const CandidateMap& map, int ix,
                                                              int iy) const {
    const int w = map.cols;
    const int h = map.rows;
    const int r = mask_r_px_;
    const int side = 2 * r + 1;
    Sums s;
    for (int dy = -r; dy <= r; ++dy) {
        const int y = iy + dy;
        if (y < 0 || y >= h)
            continue;
        const int hw = mask_half_width_[static_cast<std::size_t>(dy + r)];
        const int dx_lo = std::max(-hw, -ix);
        const int dx_hi = std::min(hw, w - 1 - ix);
        const float* row = map.row(y) + ix;
        const float* cos2 = mask_cos2_.data() + (dy + r) * side + r;
        const float* sin2 = mask_sin2_.data() + (dy + r) * side + r;
        // Per row in float (it vectorises), accumulated in double.
        float rm = 0, rmx = 0, rr2 = 0, rc2 = 0, rs2 = 0;
        for (int dx = dx_lo; dx <= dx_hi; ++dx) {
            const float v = std::max(0.0f, row[dx]);
            rm += v;
            rmx += v * static_cast<float>(dx);
            rr2 += v * static_cast<float>(dx * dx);
            rc2 += v * cos2[dx];
            rs2 += v * sin2[dx];
        }
        s.m += rm;
        s.mx += rmx;
        s.my += static_cast<double>(rm) * dy;
        s.r2 += rr2 + static_cast<double>(rm) * dy * dy;
        s.c2 += rc2;
        s.s2 += rs2;
    }
    return s;
}

bool MaskedCentroidRefiner::measure(const CandidateMap& map, double threshold, const Candidate& c,
                                    Detection& d) {
    // Works on the band-pass map in place (no window copy).
    const int w = map.cols;
    const int h = map.rows;
    const int half = static_cast<int>(std::ceil(0.5 * diameter_px_)) + 2;
    const cv::Rect win =
        cv::Rect(c.x_px - half, c.y_px - half, 2 * half + 1, 2 * half + 1) & cv::Rect(0, 0, w, h);
    if (win.width < 3 || win.height < 3)
        return false;
    // The band pass keeps about half the contrast of a small object.
    const float thr = static_cast<float>(0.5 * threshold);
    const int seed_r = std::max(1, static_cast<int>(std::lround(0.5 * diameter_px_)));
    const std::optional<int> pixels = region_.area(map.row(win.y) + win.x, w, win.width, win.height,
                                                   c.x_px - win.x, c.y_px - win.y, thr, seed_r);
    if (!pixels)
        return false;
    const double area = *pixels;
    const double eq_diameter = 2.0 * std::sqrt(area / kPi);
    if (eq_diameter < min_diameter_px_ || eq_diameter > max_diameter_px_)
        return false;

    // Starts from the candidate (the band-pass maximum), not from the region's centroid: two
    // touching objects share one region but have two maxima.
    int ix = c.x_px;
    int iy = c.y_px;
    Sums s;
    for (int it = 0; it < kMaxRefineIterations; ++it) {
        s = sumsAround(map, ix, iy);
        if (s.m <= 0)
            return false;
        const double ox = s.mx / s.m;
        const double oy = s.my / s.m;
        const int step_x = (ox > kShiftThreshold_px) - (ox < -kShiftThreshold_px);
        const int step_y = (oy > kShiftThreshold_px) - (oy < -kShiftThreshold_px);
        const int nx = std::clamp(ix + step_x, 0, w - 1);
        const int ny = std::clamp(iy + step_y, 0, h - 1);
        if ((nx == ix && ny == iy) || it + 1 == kMaxRefineIterations)
            break;
        ix = nx;
        iy = ny;
    }
    const double ox = s.mx / s.m;
    const double oy = s.my / s.m;
    const double ex = ix + ox;
    const double ey = iy + oy;
    const double max_shift = 0.75 * diameter_px_;
    if ((ex - c.x_px) * (ex - c.x_px) + (ey - c.y_px) * (ey - c.y_px) > max_shift * max_shift)
        return false;
    if (s.m < min_mass_)
        return false;
    const double ecc = std::hypot(s.c2, s.s2) / s.m;
    if (ecc > max_eccentricity_)
        return false;
    d.position_px = PixelVec{ex, ey};
    d.area_px = area;
    d.mass = s.m;
    // Radius of gyration about the centroid (the mask's second moment minus the offset²).
    d.size_px = std::sqrt(std::max(0.0, s.r2 / s.m - (ox * ox + oy * oy)));
    d.eccentricity = ecc;
    d.cap_direction.reset();
    d.cap_confidence = 0.0;
    return true;
}

}  // namespace microsteer::vision
