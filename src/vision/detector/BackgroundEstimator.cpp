#include "microsteer/vision/detector/BackgroundEstimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace microsteer::vision {

namespace {

// Samples per background tile side: enough for a stable median, few enough to stay cheap.
constexpr int kSamplesPerTileSide = 16;
// Robust standard deviation from the median absolute deviation of a Gaussian.
constexpr double kMadToSigma = 1.4826;
// Deviations beyond this many MADs (≈ 2.7 sigma) count towards the tails.
constexpr float kTailMads = 4.0f;

// The k-th smallest (0-based) of the values counted in a 256-bin histogram whose counts are
// zero outside [lo, hi]: what std::nth_element returns at index k, in O(hi − lo).
int selectFromHistogram(const std::array<int, 256>& h, int k, int lo, int hi) {
    int cum = 0;
    for (int v = lo; v <= hi; ++v) {
        cum += h[static_cast<std::size_t>(v)];
        if (cum > k)
            return v;
    }
    return 255;
}

struct TileStatistics {
    float median;
    float mad;
    double dark_moment;
    double bright_moment;
    // Integer data: gcd of the sample values' differences (0 when all are equal). Float data:
    // the smallest positive difference between two samples (0 when all are equal).
    double step;
};

// One tile of an 8-bit plane: median and MAD from a histogram, exactly what nth_element gives.
// Every loop over the bins spans only the sampled values' range (a tile's are a few dozen grey
// levels of the 256), the same sums in the same order.
TileStatistics tileFromHistogram(const cv::Mat& plane, int x0, int x1, int y0, int y1, int sx,
                                 int sy) {
    std::array<int, 256> hist{};
    int n = 0;
    int lo = 255;
    int hi = 0;
    for (int y = y0 + sy / 2; y < y1; y += sy) {
        const unsigned char* row = plane.ptr<unsigned char>(y);
        for (int x = x0 + sx / 2; x < x1; x += sx) {
            const int v = row[x];
            ++hist[static_cast<std::size_t>(v)];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            ++n;
        }
    }
    if (n == 0) {
        lo = 0;
        hi = 255;
    }
    const int m = selectFromHistogram(hist, n / 2, lo, hi);
    // Deviations from the median: none beyond the farther end of the range.
    const int max_dev = std::max(m - lo, hi - m);
    std::array<int, 256> dev;
    dev[0] = hist[static_cast<std::size_t>(m)];
    for (int k = 1; k <= max_dev; ++k) {
        dev[static_cast<std::size_t>(k)] =
            (m + k < 256 ? hist[static_cast<std::size_t>(m + k)] : 0) +
            (m - k >= 0 ? hist[static_cast<std::size_t>(m - k)] : 0);
    }
    TileStatistics t{static_cast<float>(m),
                     static_cast<float>(selectFromHistogram(dev, n / 2, 0, max_dev)), 0.0, 0.0,
                     0.0};
    int first = -1;
    int gcd = 0;
    for (int v = lo; v <= hi; ++v) {
        const int count = hist[static_cast<std::size_t>(v)];
        if (count == 0)
            continue;
        if (first < 0)
            first = v;
        if (gcd != 1)  // gcd(1, anything) is 1: almost every tile is there after two values
            gcd = std::gcd(gcd, v - first);
        const float d = static_cast<float>(v) - t.median;
        if (d < -kTailMads * t.mad - 1.0f)
            t.dark_moment -= static_cast<double>(count) * d * d * d;
        if (d > kTailMads * t.mad + 1.0f)
            t.bright_moment += static_cast<double>(count) * d * d * d;
    }
    t.step = gcd;
    return t;
}

// One tile of a wider plane: median and MAD by nth_element on the samples.
// `want_step`: float data are quantised alike everywhere, so one tile's gap is enough.
template <class T>
TileStatistics tileFromSamples(const cv::Mat& plane, int x0, int x1, int y0, int y1, int sx, int sy,
                               bool want_step, std::vector<float>& samples) {
    samples.clear();
    for (int y = y0 + sy / 2; y < y1; y += sy) {
        const T* row = plane.ptr<T>(y);
        for (int x = x0 + sx / 2; x < x1; x += sx)
            samples.push_back(static_cast<float>(row[x]));
    }
    auto mid = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
    std::nth_element(samples.begin(), mid, samples.end());
    TileStatistics t{*mid, 0.0f, 0.0, 0.0, 0.0};
    if (std::is_floating_point_v<T> && want_step) {
        // Float data: the smallest gap between distinct samples (sorted once, ≤ 1024 values).
        std::sort(samples.begin(), samples.end());
        float gap = 0.0f;
        for (std::size_t i = 1; i < samples.size(); ++i) {
            const float g = samples[i] - samples[i - 1];
            if (g > 0.0f && (gap == 0.0f || g < gap))
                gap = g;
        }
        t.step = gap;
    }
    for (float& s : samples)
        s = std::abs(s - t.median);
    std::nth_element(samples.begin(), mid, samples.end());
    t.mad = *mid;
    // One step more than 4 MAD, as for 8-bit data where the step is one grey level.
    long long gcd = 0;
    long long first = 0;
    bool have_first = false;
    const float margin = std::is_floating_point_v<T> ? 0.0f : 1.0f;
    for (int y = y0 + sy / 2; y < y1; y += sy) {
        const T* row = plane.ptr<T>(y);
        for (int x = x0 + sx / 2; x < x1; x += sx) {
            if constexpr (!std::is_floating_point_v<T>) {
                if (!have_first) {
                    first = row[x];
                    have_first = true;
                }
                // Almost all real data have a step of 1 after a few samples: stop there.
                if (gcd != 1)
                    gcd = std::gcd(gcd, static_cast<long long>(row[x]) - first);
            }
            const float v = static_cast<float>(row[x]) - t.median;
            if (v < -kTailMads * t.mad - margin)
                t.dark_moment -= static_cast<double>(v) * v * v;
            if (v > kTailMads * t.mad + margin)
                t.bright_moment += static_cast<double>(v) * v * v;
        }
    }
    if constexpr (!std::is_floating_point_v<T>)
        t.step = static_cast<double>(gcd);
    return t;
}

}  // namespace

BackgroundEstimator::BackgroundEstimator(double tile_px)
    : tile_px_(std::max(8, static_cast<int>(std::lround(tile_px)))) {
    // A tile side of L px gives at most 32 samples (every pixel below 32 px, else at least 2 px
    // apart), so this capacity is never exceeded, whatever the region size.
    samples_.reserve(static_cast<std::size_t>(4 * kSamplesPerTileSide * kSamplesPerTileSide));
}

void BackgroundEstimator::estimate(const cv::Mat& plane) {
    switch (plane.depth()) {
        case CV_8U:
            estimateT<unsigned char>(plane);
            break;
        case CV_16U:
            estimateT<unsigned short>(plane);
            break;
        default:
            estimateT<float>(plane);
            break;
    }
}

template <class T>
void BackgroundEstimator::estimateT(const cv::Mat& plane) {
    const int w = plane.cols;
    const int h = plane.rows;
    const int gw = std::max(1, (w + tile_px_ / 2) / tile_px_);
    const int gh = std::max(1, (h + tile_px_ / 2) / tile_px_);
    width_ = w;
    height_ = h;
    cols_ = gw;
    rows_ = gh;
    tiles_.resize(static_cast<std::size_t>(gw * gh));
    tile_noise_.clear();
    dark_moment_ = 0.0;
    bright_moment_ = 0.0;
    double step = 0.0;  // integer data: gcd over the tiles; float: the smallest gap
    for (int ty = 0; ty < gh; ++ty) {
        const int y0 = ty * h / gh;
        const int y1 = (ty + 1) * h / gh;
        for (int tx = 0; tx < gw; ++tx) {
            const int x0 = tx * w / gw;
            const int x1 = (tx + 1) * w / gw;
            const int sx = std::max(1, (x1 - x0) / kSamplesPerTileSide);
            const int sy = std::max(1, (y1 - y0) / kSamplesPerTileSide);
            TileStatistics t{};
            if constexpr (sizeof(T) == 1) {
                t = tileFromHistogram(plane, x0, x1, y0, y1, sx, sy);
            } else {
                t = tileFromSamples<T>(plane, x0, x1, y0, y1, sx, sy, tx == 0 && ty == 0, samples_);
            }
            tiles_[static_cast<std::size_t>(ty * gw + tx)] = t.median;
            tile_noise_.push_back(t.mad);
            dark_moment_ += t.dark_moment;
            bright_moment_ += t.bright_moment;
            if constexpr (std::is_floating_point_v<T>) {
                if (t.step > 0.0 && (step == 0.0 || t.step < step))
                    step = t.step;
            } else {
                // Two tiles can have different offsets: the gcd of the steps and of the
                // difference of their medians (a multiple of the step when the data are).
                step = static_cast<double>(
                    std::gcd(std::gcd(static_cast<long long>(step), static_cast<long long>(t.step)),
                             static_cast<long long>(t.median) - static_cast<long long>(tiles_[0])));
            }
        }
    }
    auto mid = tile_noise_.begin() + static_cast<std::ptrdiff_t>(tile_noise_.size() / 2);
    std::nth_element(tile_noise_.begin(), mid, tile_noise_.end());
    noise_ = kMadToSigma * *mid;
    // A constant plane has no visible step; one unit of the type is the smallest possible.
    step_ = step > 0.0 ? step : (std::is_floating_point_v<T> ? 1e-6 : 1.0);
}

float BackgroundEstimator::at(double x_px, double y_px) const {
    // Tile medians sit at the tile centres; bilinear in between, constant beyond.
    const double u = std::clamp((x_px + 0.5) * cols_ / width_ - 0.5, 0.0, cols_ - 1.0);
    const double v = std::clamp((y_px + 0.5) * rows_ / height_ - 0.5, 0.0, rows_ - 1.0);
    const int x0 = static_cast<int>(u);
    const int y0 = static_cast<int>(v);
    const int x1 = std::min(x0 + 1, cols_ - 1);
    const int y1 = std::min(y0 + 1, rows_ - 1);
    const double ax = u - x0;
    const double ay = v - y0;
    const auto b = [&](int x, int y) { return static_cast<double>(tile(x, y)); };
    return static_cast<float>((1 - ay) * ((1 - ax) * b(x0, y0) + ax * b(x1, y0)) +
                              ay * ((1 - ax) * b(x0, y1) + ax * b(x1, y1)));
}

}  // namespace microsteer::vision
