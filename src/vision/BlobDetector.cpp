#include "microsteer/vision/BlobDetector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "microsteer/core/ImageToLab.h"

namespace microsteer::vision {

namespace {

constexpr int kMaxRefineIterations = 10;
// Samples per background tile side: enough for a stable median, few enough to stay cheap.
constexpr int kSamplesPerTileSide = 16;
// Robust standard deviation from the median absolute deviation of a Gaussian.
constexpr double kMadToSigma = 1.4826;

int oddAtLeast1(double v) {
    int k = std::max(1, static_cast<int>(std::lround(v)));
    return (k % 2 == 0) ? k + 1 : k;
}

float pixelAt(const cv::Mat& m, int x, int y) {
    return m.depth() == CV_8U ? static_cast<float>(m.at<unsigned char>(y, x))
                              : static_cast<float>(m.at<unsigned short>(y, x));
}

}  // namespace

BlobDetector::BlobDetector(DetectorSettings settings) : settings_(settings) {
    // Lengths only: the image height is irrelevant for the scale conversion.
    const ImageToLab scale(settings_.um_per_px, 1);
    diameter_px_ =
        settings_.diameter_px ? *settings_.diameter_px : scale.toPixels(settings_.diameter_um);
    diameter_px_ = std::max(diameter_px_, 2.0);
    min_diameter_px_ =
        settings_.min_diameter_um ? scale.toPixels(*settings_.min_diameter_um) : 0.4 * diameter_px_;
    max_diameter_px_ =
        settings_.max_diameter_um ? scale.toPixels(*settings_.max_diameter_um) : 2.0 * diameter_px_;
    bandpass_ = settings_.refinement == Refinement::MaskedCentroid;
    separation_px_ = settings_.min_separation_px ? *settings_.min_separation_px : diameter_px_;
    factor_ = settings_.downsample > 0
                  ? settings_.downsample
                  : std::max(1, static_cast<int>(std::floor(diameter_px_ / 5.0)));
}

Result<void> BlobDetector::detect(const cv::Mat& image, std::vector<Detection>& out) {
    return run(image, cv::Rect(0, 0, image.cols, image.rows), out);
}

Result<void> BlobDetector::detectInRegion(const cv::Mat& image, cv::Rect roi_px,
                                          std::vector<Detection>& out) {
    return run(image, roi_px, out);
}

Result<void> BlobDetector::run(const cv::Mat& image, cv::Rect roi, std::vector<Detection>& out) {
    out.clear();
    if (image.empty()) {
        return makeError(ErrorCategory::InvalidArgument,
                         "BlobDetector: the frame is empty; pass a decoded image");
    }
    const int depth = image.depth();
    const int channels = image.channels();
    if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4) ||
        image.dims != 2) {
        return makeError(ErrorCategory::InvalidArgument,
                         "BlobDetector: unsupported frame type " + cv::typeToString(image.type()) +
                             "; expected 8- or 16-bit with 1 (grey), 3 (BGR) or 4 (BGRA) channels");
    }
    region_ = roi & cv::Rect(0, 0, image.cols, image.rows);
    if (region_.width < 3 || region_.height < 3)
        return {};

    if (auto r = selectChannel(image, region_); !r)
        return r;
    full_scale_ = depth == CV_8U ? 255.0 : 65535.0;
    estimateBackground();
    findCandidates();

    for (const Candidate& c : candidates_) {
        Detection d;
        if (measure(c, d))
            out.push_back(d);
    }

    // Two refined detections closer than the separation are one object seen twice (a plateau or
    // a ring with several maxima): keep the one with more mass.
    const double sep2 = separation_px_ * separation_px_ * 0.25;
    for (std::size_t i = 0; i < out.size(); ++i) {
        for (std::size_t j = i + 1; j < out.size();) {
            if ((out[i].position_px - out[j].position_px).squaredNorm() < sep2) {
                if (out[j].mass > out[i].mass)
                    std::swap(out[i], out[j]);
                out[j] = out.back();
                out.pop_back();
            } else {
                ++j;
            }
        }
    }
    for (Detection& d : out) {
        d.position_px += PixelVec{static_cast<double>(region_.x), static_cast<double>(region_.y)};
    }
    return {};
}

Result<void> BlobDetector::selectChannel(const cv::Mat& image, cv::Rect roi) {
    const cv::Mat view = image(roi);
    if (view.channels() == 1) {
        plane_ = view;
        return {};
    }
    if (settings_.channel == Channel::Gray) {
        cv::cvtColor(view, plane_f_,
                     view.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    } else {
        const int index = settings_.channel == Channel::Blue    ? 0
                          : settings_.channel == Channel::Green ? 1
                                                                : 2;
        cv::extractChannel(view, plane_f_, index);
    }
    // plane_f_ owns the converted pixels; plane_ only ever views (never written).
    plane_ = plane_f_;
    return {};
}

void BlobDetector::estimateBackground() {
    const int w = plane_.cols;
    const int h = plane_.rows;
    const int tile = std::max(8, static_cast<int>(std::lround(settings_.background_scale_px)));
    const int gw = std::max(1, (w + tile / 2) / tile);
    const int gh = std::max(1, (h + tile / 2) / tile);
    background_.create(gh, gw, CV_32F);

    double noise_sum = 0.0;
    samples_.clear();
    std::vector<float>& noises = window_;  // reused scratch
    noises.clear();
    long dark_tail = 0;
    long bright_tail = 0;
    for (int ty = 0; ty < gh; ++ty) {
        const int y0 = ty * h / gh;
        const int y1 = (ty + 1) * h / gh;
        for (int tx = 0; tx < gw; ++tx) {
            const int x0 = tx * w / gw;
            const int x1 = (tx + 1) * w / gw;
            const int sx = std::max(1, (x1 - x0) / kSamplesPerTileSide);
            const int sy = std::max(1, (y1 - y0) / kSamplesPerTileSide);
            samples_.clear();
            for (int y = y0 + sy / 2; y < y1; y += sy) {
                for (int x = x0 + sx / 2; x < x1; x += sx)
                    samples_.push_back(pixelAt(plane_, x, y));
            }
            auto mid = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.size() / 2);
            std::nth_element(samples_.begin(), mid, samples_.end());
            const float median = *mid;
            background_.at<float>(ty, tx) = median;
            for (float& s : samples_)
                s = std::abs(s - median);
            std::nth_element(samples_.begin(), mid, samples_.end());
            const float mad = *mid;
            noises.push_back(mad);
            // Tails beyond 4 MAD (≈ 2.7 sigma) decide the automatic polarity.
            for (int y = y0 + sy / 2; y < y1; y += sy) {
                for (int x = x0 + sx / 2; x < x1; x += sx) {
                    const float v = pixelAt(plane_, x, y) - median;
                    if (v < -4.0f * mad - 1.0f)
                        ++dark_tail;
                    if (v > 4.0f * mad + 1.0f)
                        ++bright_tail;
                }
            }
        }
    }
    auto mid = noises.begin() + static_cast<std::ptrdiff_t>(noises.size() / 2);
    std::nth_element(noises.begin(), mid, noises.end());
    noise_sum = *mid;
    noise_ = kMadToSigma * noise_sum;

    last_polarity_ = settings_.polarity;
    if (last_polarity_ == Polarity::Auto) {
        last_polarity_ = dark_tail >= bright_tail ? Polarity::Dark : Polarity::Bright;
    }
    polarity_sign_ = last_polarity_ == Polarity::Dark ? -1.0 : 1.0;
    last_threshold_ = settings_.threshold ? *settings_.threshold
                                          : std::max(settings_.threshold_sigma * noise_,
                                                     settings_.min_contrast_fraction * full_scale_);
}

void BlobDetector::findCandidates() {
    candidates_.clear();
    const int f = bandpass_ ? 1 : std::min(factor_, std::min(plane_.cols, plane_.rows) / 3);
    const int fac = std::max(1, f);
    tile_px_small_ = fac;
    const int sw = plane_.cols / fac;
    const int sh = plane_.rows / fac;
    if (fac == 1) {
        plane_.convertTo(small_, CV_32F);
    } else {
        cv::resize(plane_(cv::Rect(0, 0, sw * fac, sh * fac)), dilated_small_, cv::Size(sw, sh), 0,
                   0, cv::INTER_AREA);
        dilated_small_.convertTo(small_, CV_32F);
    }
    if (background_.total() == 1) {
        background_small_.create(sh, sw, CV_32F);
        background_small_.setTo(background_.at<float>(0, 0));
    } else {
        cv::resize(background_, background_small_, cv::Size(sw, sh), 0, 0, cv::INTER_LINEAR);
    }
    cv::subtract(small_, background_small_, signal_small_);
    if (polarity_sign_ < 0)
        signal_small_ *= -1.0;

    if (bandpass_) {
        // Crocker–Grier band pass at full resolution: noise removed by a Gaussian of 1 px, the
        // local background by a box of one diameter. The centroid is measured on this map.
        const int k = oddAtLeast1(diameter_px_);
        cv::GaussianBlur(signal_small_, smooth_small_, cv::Size(5, 5), 1.0, 1.0,
                         cv::BORDER_REPLICATE);
        cv::boxFilter(signal_small_, background_small_, CV_32F, cv::Size(k, k), cv::Point(-1, -1),
                      true, cv::BORDER_REPLICATE);
        cv::subtract(smooth_small_, background_small_, smooth_small_);
    } else {
        // A box of half a diameter fills rings and halos, so each object has one maximum at its
        // centre, and stays small enough to separate crowded neighbours.
        const int k = oddAtLeast1(0.5 * diameter_px_ / fac);
        cv::boxFilter(signal_small_, smooth_small_, CV_32F, cv::Size(k, k), cv::Point(-1, -1), true,
                      cv::BORDER_REPLICATE);
    }
    const int r = std::max(1, static_cast<int>(std::lround(0.5 * separation_px_ / fac)));
    if (dilate_kernel_.rows != 2 * r + 1) {
        dilate_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1));
    }
    cv::dilate(smooth_small_, dilated_small_, dilate_kernel_, cv::Point(-1, -1), 1,
               cv::BORDER_REPLICATE);

    // The smoothed map of an object that just reaches the threshold everywhere is ≈ half of it
    // at the centre (disc area over box area, minus the halo); below that it is noise.
    const float score_min = static_cast<float>(0.3 * last_threshold_);
    for (int y = 0; y < sh; ++y) {
        const float* s = smooth_small_.ptr<float>(y);
        const float* d = dilated_small_.ptr<float>(y);
        for (int x = 0; x < sw; ++x) {
            if (s[x] >= score_min && s[x] >= d[x]) {
                candidates_.push_back({x * fac + fac / 2, y * fac + fac / 2, s[x]});
            }
        }
    }
}

double BlobDetector::backgroundAt(double x_px, double y_px) const {
    const double fac = tile_px_small_;
    const double sx = std::clamp((x_px - 0.5 * (fac - 1)) / fac, 0.0, background_small_.cols - 1.0);
    const double sy = std::clamp((y_px - 0.5 * (fac - 1)) / fac, 0.0, background_small_.rows - 1.0);
    const int x0 = static_cast<int>(sx);
    const int y0 = static_cast<int>(sy);
    const int x1 = std::min(x0 + 1, background_small_.cols - 1);
    const int y1 = std::min(y0 + 1, background_small_.rows - 1);
    const double ax = sx - x0;
    const double ay = sy - y0;
    const auto b = [&](int x, int y) {
        return static_cast<double>(background_small_.at<float>(y, x));
    };
    return (1 - ay) * ((1 - ax) * b(x0, y0) + ax * b(x1, y0)) +
           ay * ((1 - ax) * b(x0, y1) + ax * b(x1, y1));
}

bool BlobDetector::measure(const Candidate& c, Detection& d) {
    // The window holds the object and its halo; measurements use discs around the estimate
    // so that the result does not depend on where the window happens to be cut.
    const int half = bandpass_ ? static_cast<int>(std::ceil(0.5 * diameter_px_)) + 2
                               : static_cast<int>(std::ceil(0.75 * diameter_px_)) + 1;
    const cv::Rect win = cv::Rect(c.x_px - half, c.y_px - half, 2 * half + 1, 2 * half + 1) &
                         cv::Rect(0, 0, plane_.cols, plane_.rows);
    if (win.width < 3 || win.height < 3)
        return false;
    const int ww = win.width;
    const int wh = win.height;
    const std::size_t n = static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh);
    window_.resize(n);
    const float bg = static_cast<float>(backgroundAt(c.x_px, c.y_px));
    const float sign = static_cast<float>(polarity_sign_);
    for (int y = 0; y < wh; ++y) {
        if (bandpass_) {
            const float* row = smooth_small_.ptr<float>(win.y + y) + win.x;
            std::copy(row, row + ww, window_.begin() + y * ww);
            continue;
        }
        for (int x = 0; x < ww; ++x) {
            window_[static_cast<std::size_t>(y * ww + x)] =
                sign * (pixelAt(plane_, win.x + x, win.y + y) - bg);
        }
    }
    const auto at = [&](int x, int y) { return window_[static_cast<std::size_t>(y * ww + x)]; };

    // Connected region above threshold, grown from the strongest pixel near the candidate.
    // The band pass keeps about half the contrast of a small object.
    const float thr = static_cast<float>(bandpass_ ? 0.5 * last_threshold_ : last_threshold_);
    const int cx0 = c.x_px - win.x;
    const int cy0 = c.y_px - win.y;
    const int seed_r = std::max(1, static_cast<int>(std::lround(0.5 * diameter_px_)));
    int seed = -1;
    float seed_v = thr;
    for (int y = std::max(0, cy0 - seed_r); y <= std::min(wh - 1, cy0 + seed_r); ++y) {
        for (int x = std::max(0, cx0 - seed_r); x <= std::min(ww - 1, cx0 + seed_r); ++x) {
            if (at(x, y) >= seed_v) {
                seed_v = at(x, y);
                seed = y * ww + x;
            }
        }
    }
    if (seed < 0)
        return false;
    visited_.assign(n, 0);
    stack_.clear();
    stack_.push_back(seed);
    visited_[static_cast<std::size_t>(seed)] = 1;
    double area = 0.0;
    while (!stack_.empty()) {
        const int p = stack_.back();
        stack_.pop_back();
        const int px = p % ww;
        const int py = p / ww;
        area += 1.0;
        const int nb[4] = {p - 1, p + 1, p - ww, p + ww};
        const bool ok[4] = {px > 0, px<ww - 1, py> 0, py < wh - 1};
        for (int i = 0; i < 4; ++i) {
            if (!ok[i])
                continue;
            const auto q = static_cast<std::size_t>(nb[i]);
            if (visited_[q] || window_[q] < thr)
                continue;
            visited_[q] = 1;
            stack_.push_back(nb[i]);
        }
    }
    const double eq_diameter = 2.0 * std::sqrt(area / M_PI);
    if (eq_diameter < min_diameter_px_ || eq_diameter > max_diameter_px_)
        return false;

    // Start from the candidate (the smoothed maximum), not from the region's centroid: two
    // touching objects share one region but have two maxima.
    double ex = cx0;
    double ey = cy0;
    const double r_mask = std::max(1.0, std::floor(0.5 * diameter_px_));
    const double r_mask2 = r_mask * r_mask;

    const auto maskedCentroid = [&](double& x, double& y) {
        for (int it = 0; it < kMaxRefineIterations; ++it) {
            double mx = 0.0;
            double my = 0.0;
            double m = 0.0;
            const int x_lo = std::max(0, static_cast<int>(std::floor(x - r_mask)));
            const int x_hi = std::min(ww - 1, static_cast<int>(std::ceil(x + r_mask)));
            const int y_lo = std::max(0, static_cast<int>(std::floor(y - r_mask)));
            const int y_hi = std::min(wh - 1, static_cast<int>(std::ceil(y + r_mask)));
            for (int yy = y_lo; yy <= y_hi; ++yy) {
                for (int xx = x_lo; xx <= x_hi; ++xx) {
                    const double dx = xx - x;
                    const double dy = yy - y;
                    if (dx * dx + dy * dy > r_mask2)
                        continue;
                    const double v = std::max(0.0f, at(xx, yy));
                    mx += v * xx;
                    my += v * yy;
                    m += v;
                }
            }
            if (m <= 0)
                return;
            const double nx = mx / m;
            const double ny = my / m;
            const double shift = std::hypot(nx - x, ny - y);
            x = nx;
            y = ny;
            if (shift < 1e-3)
                return;
        }
    };

    if (settings_.refinement == Refinement::MaskedCentroid) {
        maskedCentroid(ex, ey);
    } else {
        // Radial symmetry: gradients at the corners between pixels (Roberts cross), smoothed by
        // 3×3; the centre minimises the weighted squared distance to all gradient lines.
        const int gw = ww - 1;
        const int gh = wh - 1;
        grad_x_.resize(static_cast<std::size_t>(gw * gh));
        grad_y_.resize(static_cast<std::size_t>(gw * gh));
        for (int y = 0; y < gh; ++y) {
            for (int x = 0; x < gw; ++x) {
                const float a = at(x, y);
                const float b = at(x + 1, y);
                const float cc = at(x, y + 1);
                const float dd = at(x + 1, y + 1);
                grad_x_[static_cast<std::size_t>(y * gw + x)] = 0.5f * (b + dd - a - cc);
                grad_y_[static_cast<std::size_t>(y * gw + x)] = 0.5f * (cc + dd - a - b);
            }
        }
        // 3×3 smoothing once, not per pass.
        smooth_x_.assign(static_cast<std::size_t>(gw * gh), 0.0f);
        smooth_y_.assign(static_cast<std::size_t>(gw * gh), 0.0f);
        for (int y = 1; y < gh - 1; ++y) {
            for (int x = 1; x < gw - 1; ++x) {
                float sx = 0.0f;
                float sy = 0.0f;
                for (int j = -1; j <= 1; ++j) {
                    const std::size_t row = static_cast<std::size_t>((y + j) * gw + x);
                    sx += grad_x_[row - 1] + grad_x_[row] + grad_x_[row + 1];
                    sy += grad_y_[row - 1] + grad_y_[row] + grad_y_[row + 1];
                }
                smooth_x_[static_cast<std::size_t>(y * gw + x)] = sx;
                smooth_y_[static_cast<std::size_t>(y * gw + x)] = sy;
            }
        }
        const double r_fit = settings_.radial_outer_fraction * diameter_px_ + 1.0;
        const double r_inner = settings_.radial_inner_fraction * diameter_px_;
        const double r_fit2 = r_fit * r_fit;
        const double r_inner2 = r_inner * r_inner;
        for (int pass = 0; pass < 3; ++pass) {
            double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
            for (int y = 1; y < gh - 1; ++y) {
                for (int x = 1; x < gw - 1; ++x) {
                    const double px = x + 0.5;
                    const double py = y + 0.5;
                    const double dist2 = (px - ex) * (px - ex) + (py - ey) * (py - ey);
                    if (dist2 > r_fit2 || dist2 < r_inner2)
                        continue;
                    const double gx = smooth_x_[static_cast<std::size_t>(y * gw + x)];
                    const double gy = smooth_y_[static_cast<std::size_t>(y * gw + x)];
                    const double g2 = gx * gx + gy * gy;
                    if (g2 <= 0)
                        continue;
                    // Weighted by the squared gradient: the edges (where the position
                    // information is) dominate, flat noisy areas do not.
                    const double w = g2;
                    // Unit normal to the gradient line.
                    const double inv = 1.0 / std::sqrt(g2);
                    const double nx = -gy * inv;
                    const double ny = gx * inv;
                    const double wnx = w * nx;
                    const double wny = w * ny;
                    a11 += wnx * nx;
                    a12 += wnx * ny;
                    a22 += wny * ny;
                    const double proj = nx * px + ny * py;
                    b1 += wnx * proj;
                    b2 += wny * proj;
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
    if (!(std::isfinite(ex) && std::isfinite(ey)))
        return false;
    if (std::hypot(ex - cx0, ey - cy0) > 0.75 * diameter_px_)
        return false;

    // Moments about the centre (trackpy's mass, size and eccentricity).
    double mass = 0, r2 = 0, c2 = 0, s2 = 0, mx = 0, my = 0;
    for (int y = 0; y < wh; ++y) {
        for (int x = 0; x < ww; ++x) {
            const double dx = x - ex;
            const double dy = y - ey;
            const double rr = dx * dx + dy * dy;
            if (rr > r_mask2)
                continue;
            const double v = std::max(0.0f, at(x, y));
            mass += v;
            r2 += v * rr;
            mx += v * x;
            my += v * y;
            if (rr > 0.25) {
                c2 += v * (dx * dx - dy * dy) / rr;
                s2 += v * 2.0 * dx * dy / rr;
            }
        }
    }
    if (mass <= 0 || mass < settings_.min_mass)
        return false;
    const double ecc = std::hypot(c2, s2) / mass;
    if (ecc > settings_.max_eccentricity)
        return false;

    d.position_px = PixelVec{win.x + ex, win.y + ey};
    d.area_px = area;
    d.mass = mass;
    d.size_px = std::sqrt(r2 / mass);
    d.eccentricity = ecc;
    // The darker cap pulls the signal centroid towards itself; centre minus centroid points
    // away from the cap.
    const Vec2 offset{ex - mx / mass, ey - my / mass};
    if (offset.norm() > settings_.min_cap_offset_fraction * 0.5 * diameter_px_) {
        d.cap_direction = offset.normalized();
    } else {
        d.cap_direction.reset();
    }
    return true;
}

}  // namespace microsteer::vision
