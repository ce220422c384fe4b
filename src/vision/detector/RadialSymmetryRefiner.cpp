#include "microsteer/vision/detector/RadialSymmetryRefiner.h"

#include "microsteer/vision/detector/CapEstimator.h"

#include <algorithm>
#include <cmath>

namespace microsteer::vision {

namespace {
constexpr double kPi = 3.14159265358979323846;

// out[x] = in[x − stride] + in[x] + in[x + stride] for x in [1, w − 1).
void verticalSum3(const float* __restrict in, std::size_t stride, int w, float* __restrict out) {
    const float* __restrict up = in - stride;
    const float* __restrict down = in + stride;
    for (int x = 1; x < w - 1; ++x)
        out[x] = up[x] + in[x] + down[x];
}

}  // namespace

RadialSymmetryRefiner::RadialSymmetryRefiner(const DetectorSettings& settings,
                                             const DetectorGeometry& geometry)
    : diameter_px_(geometry.diameter_px)
    , min_diameter_px_(geometry.min_diameter_px)
    , max_diameter_px_(geometry.max_diameter_px)
    , inner_fraction_(settings.radial_inner_fraction)
    , outer_fraction_(settings.radial_outer_fraction)
    , min_mass_(settings.min_mass)
    , max_eccentricity_(settings.max_eccentricity)
    , min_cap_offset_fraction_(settings.min_cap_offset_fraction)
    , cap_offset_floor_(settings.cap_offset_floor) {}

bool RadialSymmetryRefiner::measure(const cv::Mat& plane, const BackgroundEstimator& background,
                                    float sign, double threshold, const Candidate& c,
                                    Detection& d) {
    if (plane.depth() == CV_8U)
        return measureT<unsigned char>(plane, background, sign, threshold, c, d);
    if (plane.depth() == CV_16U)
        return measureT<unsigned short>(plane, background, sign, threshold, c, d);
    return measureT<float>(plane, background, sign, threshold, c, d);
}

template <class T>
bool RadialSymmetryRefiner::measureT(const cv::Mat& plane, const BackgroundEstimator& background,
                                     float sign, double threshold, const Candidate& c,
                                     Detection& d) {
    // The window holds the object and its halo; measurements use discs around the estimate
    // so that the result does not depend on where the window happens to be cut.
    const int half = static_cast<int>(std::ceil(0.75 * diameter_px_)) + 1;
    const cv::Rect win = cv::Rect(c.x_px - half, c.y_px - half, 2 * half + 1, 2 * half + 1) &
                         cv::Rect(0, 0, plane.cols, plane.rows);
    if (win.width < 3 || win.height < 3)
        return false;
    const int ww = win.width;
    const int wh = win.height;
    window_.resize(static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh));
    const float bg = background.at(c.x_px, c.y_px);
    for (int y = 0; y < wh; ++y) {
        const T* in = plane.ptr<T>(win.y + y) + win.x;
        float* o = window_.data() + static_cast<std::size_t>(y) * ww;
        for (int x = 0; x < ww; ++x)
            o[x] = sign * (static_cast<float>(in[x]) - bg);
    }

    const int cx0 = c.x_px - win.x;
    const int cy0 = c.y_px - win.y;
    const int seed_r = std::max(1, static_cast<int>(std::lround(0.5 * diameter_px_)));
    const std::optional<int> pixels =
        region_.area(window_.data(), ww, ww, wh, cx0, cy0, static_cast<float>(threshold), seed_r);
    if (!pixels)
        return false;
    const double area = *pixels;
    const double eq_diameter = 2.0 * std::sqrt(area / kPi);
    if (eq_diameter < min_diameter_px_ || eq_diameter > max_diameter_px_)
        return false;

    // Start from the candidate (the smoothed maximum), not from the region's centroid: two
    // touching objects share one region but have two maxima.
    double ex = cx0;
    double ey = cy0;
    smoothedGradients(ww, wh);
    fitCentre(ww, wh, ex, ey);
    if (!(std::isfinite(ex) && std::isfinite(ey)))
        return false;
    if (std::hypot(ex - cx0, ey - cy0) > 0.75 * diameter_px_)
        return false;
    return moments(ww, wh, ex, ey, area, win.x, win.y, background.noiseSigma(), d);
}

void RadialSymmetryRefiner::smoothedGradients(int ww, int wh) {
    // Gradients at the corners between pixels (Roberts cross), then smoothed by 3×3.
    const int gw = ww - 1;
    const int gh = wh - 1;
    const std::size_t gn = static_cast<std::size_t>(gw) * static_cast<std::size_t>(gh);
    grad_x_.resize(gn);
    grad_y_.resize(gn);
    for (int y = 0; y < gh; ++y) {
        const float* r0 = window_.data() + static_cast<std::size_t>(y) * ww;
        const float* r1 = r0 + ww;
        float* gx = grad_x_.data() + static_cast<std::size_t>(y) * gw;
        float* gy = grad_y_.data() + static_cast<std::size_t>(y) * gw;
        for (int x = 0; x < gw; ++x) {
            gx[x] = 0.5f * (r0[x + 1] + r1[x + 1] - r0[x] - r1[x]);
            gy[x] = 0.5f * (r1[x] + r1[x + 1] - r0[x] - r0[x + 1]);
        }
    }
    // 3×3 smoothing, separable, once (not per pass): horizontal sums then vertical.
    row_sum_x_.resize(gn);
    row_sum_y_.resize(gn);
    for (int y = 0; y < gh; ++y) {
        const float* gx = grad_x_.data() + static_cast<std::size_t>(y) * gw;
        const float* gy = grad_y_.data() + static_cast<std::size_t>(y) * gw;
        float* hx = row_sum_x_.data() + static_cast<std::size_t>(y) * gw;
        float* hy = row_sum_y_.data() + static_cast<std::size_t>(y) * gw;
        for (int x = 1; x < gw - 1; ++x) {
            hx[x] = gx[x - 1] + gx[x] + gx[x + 1];
            hy[x] = gy[x - 1] + gy[x] + gy[x + 1];
        }
    }
    // The smoothed gradients overwrite the raw ones (rows 1..gh-2, columns 1..gw-2). The
    // buffers are distinct (restrict): the compiler vectorises instead of checking aliasing
    // per element; each value is the same three additions in the same order.
    for (int y = 1; y < gh - 1; ++y) {
        const std::size_t o = static_cast<std::size_t>(y) * gw;
        verticalSum3(row_sum_x_.data() + o, gw, gw, grad_x_.data() + o);
        verticalSum3(row_sum_y_.data() + o, gw, gw, grad_y_.data() + o);
    }
}

void RadialSymmetryRefiner::fitCentre(int ww, int wh, double& ex, double& ey) const {
    // The centre minimises the squared distance to all gradient lines, weighted by |∇I|² (the
    // edges, where the position information is, dominate; flat noisy areas do not). With that
    // weight the normal equations need no square root: for a gradient (gx,gy) at p the line's
    // terms are gy², −gx·gy, gx² and gy(gy·px − gx·py), gx(gx·py − gy·px). Three passes, so
    // the annulus ends up centred on the result.
    const int gw = ww - 1;
    const int gh = wh - 1;
    const double r_fit = outer_fraction_ * diameter_px_ + 1.0;
    const double r_inner = inner_fraction_ * diameter_px_;
    const double r_fit2 = r_fit * r_fit;
    const double r_inner2 = r_inner * r_inner;
    for (int pass = 0; pass < 3; ++pass) {
        double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
        // Only the rows and columns that can reach the annulus.
        const int y_lo = std::max(1, static_cast<int>(std::floor(ey - 0.5 - r_fit)));
        const int y_hi = std::min(gh - 2, static_cast<int>(std::ceil(ey - 0.5 + r_fit)));
        const int x_lo = std::max(1, static_cast<int>(std::floor(ex - 0.5 - r_fit)));
        const int x_hi = std::min(gw - 2, static_cast<int>(std::ceil(ex - 0.5 + r_fit)));
        for (int y = y_lo; y <= y_hi; ++y) {
            const double py = y + 0.5;
            const double dy2 = (py - ey) * (py - ey);
            const float* gxr = grad_x_.data() + static_cast<std::size_t>(y) * gw;
            const float* gyr = grad_y_.data() + static_cast<std::size_t>(y) * gw;
            for (int x = x_lo; x <= x_hi; ++x) {
                const double px = x + 0.5;
                const double dist2 = (px - ex) * (px - ex) + dy2;
                if (dist2 > r_fit2 || dist2 < r_inner2)
                    continue;
                const double gx = gxr[x];
                const double gy = gyr[x];
                a11 += gy * gy;
                a12 -= gx * gy;
                a22 += gx * gx;
                const double cr = gy * px - gx * py;
                b1 += gy * cr;
                b2 -= gx * cr;
            }
        }
        const double det = a11 * a22 - a12 * a12;
        if (!(std::abs(det) > 1e-12 * (a11 + a22) * (a11 + a22)))
            break;
        const double nx = (a22 * b1 - a12 * b2) / det;
        const double ny = (a11 * b2 - a12 * b1) / det;
        const double shift = std::hypot(nx - ex, ny - ey);
        ex = nx;
        ey = ny;
        if (shift < 1e-3)
            break;
    }
}

bool RadialSymmetryRefiner::moments(int ww, int wh, double ex, double ey, double area, int win_x,
                                    int win_y, double noise_sigma, Detection& d) const {
    // Moments about the centre (trackpy's mass, size and eccentricity) in a disc of the
    // expected diameter.
    const double r_mask = std::max(1.0, std::floor(0.5 * diameter_px_));
    const double r_mask2 = r_mask * r_mask;
    double mass = 0, r2 = 0, c2 = 0, s2 = 0;
    const int y_lo = std::max(0, static_cast<int>(std::floor(ey - r_mask)));
    const int y_hi = std::min(wh - 1, static_cast<int>(std::ceil(ey + r_mask)));
    const int x_lo = std::max(0, static_cast<int>(std::floor(ex - r_mask)));
    const int x_hi = std::min(ww - 1, static_cast<int>(std::ceil(ex + r_mask)));
    for (int y = y_lo; y <= y_hi; ++y) {
        for (int x = x_lo; x <= x_hi; ++x) {
            const double dx = x - ex;
            const double dy = y - ey;
            const double rr = dx * dx + dy * dy;
            if (rr > r_mask2)
                continue;
            const double v = std::max(0.0f, window_[static_cast<std::size_t>(y * ww + x)]);
            mass += v;
            r2 += v * rr;
            if (rr > 0.25) {
                c2 += v * (dx * dx - dy * dy) / rr;
                s2 += v * 2.0 * dx * dy / rr;
            }
        }
    }
    if (mass <= 0 || mass < min_mass_)
        return false;
    const double ecc = std::hypot(c2, s2) / mass;
    if (ecc > max_eccentricity_)
        return false;

    d.position_px = PixelVec{win_x + ex, win_y + ey};
    d.area_px = area;
    d.mass = mass;
    d.size_px = std::sqrt(r2 / mass);
    d.eccentricity = ecc;
    // The cap: a separate measurement around the centre just found (CapEstimator.h).
    const CapMeasurement cap =
        measureCap(CapEstimatorInput{window_.data(), ww, wh, ex, ey, diameter_px_, noise_sigma,
                                     min_cap_offset_fraction_, cap_offset_floor_});
    d.cap_direction = cap.direction;
    d.cap_confidence = cap.confidence;
    return true;
}

}  // namespace microsteer::vision
