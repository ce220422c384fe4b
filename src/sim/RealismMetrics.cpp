#include "microsteer/sim/RealismMetrics.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "microsteer/core/Angles.h"

namespace microsteer::sim {

namespace {

cv::Mat asFloat(const cv::Mat& grey) {
    if (grey.channels() != 1) {
        throw std::invalid_argument("realism metrics: one channel expected");
    }
    cv::Mat f;
    grey.convertTo(f, CV_64F);
    return f;
}

}  // namespace

BackgroundSpectrum::BackgroundSpectrum(int tile_px) : tile_px_(tile_px) {
    if (tile_px < 8 || (tile_px & (tile_px - 1)) != 0) {
        throw std::invalid_argument("BackgroundSpectrum: tile size must be a power of two >= 8");
    }
    for (double f = 1.0 / tile_px; f < 0.5; f *= 2.0) {
        edges_.push_back(f);
    }
    edges_.push_back(0.5);
    edges_.push_back(0.7072);  // the corner of the frequency square
    const std::size_t rings = edges_.size() - 1;
    sum_.assign(rings, 0.0);
    count_.assign(rings, 0.0);
    ring_of_bin_.assign(static_cast<std::size_t>(tile_px) * tile_px, -1);
    for (int v = 0; v < tile_px; ++v) {
        for (int u = 0; u < tile_px; ++u) {
            const double fu = (u <= tile_px / 2 ? u : u - tile_px) / static_cast<double>(tile_px);
            const double fv = (v <= tile_px / 2 ? v : v - tile_px) / static_cast<double>(tile_px);
            const double f = std::hypot(fu, fv);
            for (std::size_t i = 0; i < rings; ++i) {
                if (f >= edges_[i] && f < edges_[i + 1]) {
                    ring_of_bin_[static_cast<std::size_t>(v) * tile_px + u] = static_cast<int>(i);
                }
            }
        }
    }
    window_.create(tile_px, tile_px, CV_64F);
    for (int r = 0; r < tile_px; ++r) {
        for (int c = 0; c < tile_px; ++c) {
            const double wr = 0.5 - 0.5 * std::cos(2.0 * kPi * (r + 0.5) / tile_px);
            const double wc = 0.5 - 0.5 * std::cos(2.0 * kPi * (c + 0.5) / tile_px);
            window_.at<double>(r, c) = wr * wc;
            window_power_ += wr * wc * wr * wc;
        }
    }
}

int BackgroundSpectrum::add(const cv::Mat& grey, std::span<const PixelVec> particles,
                            double clearance_px) {
    const cv::Mat image = asFloat(grey);
    int used = 0;
    for (int r0 = 0; r0 + tile_px_ <= image.rows; r0 += tile_px_) {
        for (int c0 = 0; c0 + tile_px_ <= image.cols; c0 += tile_px_) {
            const bool clear = std::none_of(particles.begin(), particles.end(), [&](PixelVec p) {
                const double dx = std::max({c0 - p.x, 0.0, p.x - (c0 + tile_px_ - 1)});
                const double dy = std::max({r0 - p.y, 0.0, p.y - (r0 + tile_px_ - 1)});
                return std::hypot(dx, dy) < clearance_px;
            });
            if (!clear) {
                continue;
            }
            cv::Mat tile = image(cv::Rect(c0, r0, tile_px_, tile_px_)).clone();
            const double mean = cv::mean(tile)[0];
            if (mean <= 0.0) {
                continue;
            }
            tile = tile / mean - 1.0;
            variance_sum_ += cv::mean(tile.mul(tile))[0];
            cv::Mat spectrum;
            cv::dft(tile.mul(window_), spectrum, cv::DFT_COMPLEX_OUTPUT);
            for (int v = 0; v < tile_px_; ++v) {
                const cv::Vec2d* line = spectrum.ptr<cv::Vec2d>(v);
                for (int u = 0; u < tile_px_; ++u) {
                    const int ring = ring_of_bin_[static_cast<std::size_t>(v) * tile_px_ + u];
                    if (ring >= 0) {
                        sum_[static_cast<std::size_t>(ring)] +=
                            (line[u][0] * line[u][0] + line[u][1] * line[u][1]) / window_power_;
                        count_[static_cast<std::size_t>(ring)] += 1.0;
                    }
                }
            }
            ++used;
        }
    }
    tiles_ += used;
    return used;
}

std::vector<double> BackgroundSpectrum::power() const {
    std::vector<double> p(sum_.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p[i] = count_[i] > 0.0 ? sum_[i] / count_[i] : 0.0;
    }
    return p;
}

double BackgroundSpectrum::relativeRms() const {
    return tiles_ > 0 ? std::sqrt(variance_sum_ / tiles_) : 0.0;
}

RadialProfile::RadialProfile(double step, double max_over_radius) : step_(step) {
    const auto n = static_cast<std::size_t>(std::floor(max_over_radius / step + 1e-9)) + 1;
    sum_.assign(n, 0.0);
    count_.assign(n, 0.0);
}

void RadialProfile::add(const cv::Mat& grey, PixelVec c, double radius_px) {
    const double outer = 3.5 * radius_px;
    if (c.x - outer < 0 || c.y - outer < 0 || c.x + outer > grey.cols - 1 ||
        c.y + outer > grey.rows - 1) {
        return;
    }
    const cv::Mat image = asFloat(grey);
    const int c0 = static_cast<int>(std::floor(c.x - outer));
    const int c1 = static_cast<int>(std::ceil(c.x + outer));
    const int r0 = static_cast<int>(std::floor(c.y - outer));
    const int r1 = static_cast<int>(std::ceil(c.y + outer));
    std::vector<double> ring;
    std::vector<double> sum(sum_.size(), 0.0);
    std::vector<double> count(sum_.size(), 0.0);
    for (int r = r0; r <= r1; ++r) {
        for (int col = c0; col <= c1; ++col) {
            const double rho = std::hypot(col - c.x, r - c.y) / radius_px;
            const double v = image.at<double>(r, col);
            if (rho >= 2.5 && rho <= 3.5) {
                ring.push_back(v);
            }
            const auto i = static_cast<std::size_t>(std::lround(rho / step_));
            if (i < sum.size()) {
                sum[i] += v;
                count[i] += 1.0;
            }
        }
    }
    std::nth_element(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(ring.size() / 2),
                     ring.end());
    const double background = ring[ring.size() / 2];
    if (background <= 0.0) {
        return;
    }
    for (std::size_t i = 0; i < sum.size(); ++i) {
        if (count[i] > 0.0) {
            sum_[i] += sum[i] / count[i] / background;
            count_[i] += 1.0;
        }
    }
    ++beads_;
}

std::vector<double> RadialProfile::profile() const {
    std::vector<double> p(sum_.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p[i] = count_[i] > 0.0 ? sum_[i] / count_[i] : 0.0;
    }
    return p;
}

}  // namespace microsteer::sim
