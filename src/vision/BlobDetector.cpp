#include "microsteer/vision/BlobDetector.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>

#include "microsteer/core/ImageToLab.h"

namespace microsteer::vision {

namespace {

constexpr int kMaxRefineIterations = 10;
// Samples per background tile side: enough for a stable median, few enough to stay cheap.
constexpr int kSamplesPerTileSide = 16;
// Robust standard deviation from the median absolute deviation of a Gaussian.
constexpr double kMadToSigma = 1.4826;
// The masked centroid moves its integer centre when the centroid is this far off (trackpy's
// SHIFT_THRESH): the final offset is then always under one pixel, as in trackpy.
constexpr double kShiftThreshold_px = 0.6;
constexpr double kPi = 3.14159265358979323846;

int oddAtLeast1(double v) {
    int k = std::max(1, static_cast<int>(std::lround(v)));
    return (k % 2 == 0) ? k + 1 : k;
}

// The k-th smallest (0-based) of the values counted in a 256-bin histogram: what
// std::nth_element returns at index k, in O(256).
int selectFromHistogram(const std::array<int, 256>& h, int k) {
    int cum = 0;
    for (int v = 0; v < 256; ++v) {
        cum += h[static_cast<std::size_t>(v)];
        if (cum > k)
            return v;
    }
    return 255;
}

// Integer sums of a box of 2·rad+1 along a row with replicated borders: a running sum. The
// interior is split into four segments whose running sums are independent, so the additions
// of the four chains overlap instead of waiting on each other.
template <class Acc>
void boxRow(const Acc* in, int w, int rad, Acc* out) {
    const auto direct = [&](int x) {
        Acc s = 0;
        for (int i = x - rad; i <= x + rad; ++i)
            s = static_cast<Acc>(s + in[std::clamp(i, 0, w - 1)]);
        return s;
    };
    const int lo = std::min(w, rad + 1);
    const int hi = std::max(lo, w - rad);
    Acc s = direct(0);
    out[0] = s;
    for (int x = 1; x < lo; ++x) {
        s = static_cast<Acc>(s + in[std::min(x + rad, w - 1)] - in[0]);
        out[x] = s;
    }
    const int len = (hi - lo) / 4;
    if (len > 0) {
        const int x0 = lo;
        const int x1 = lo + len;
        const int x2 = lo + 2 * len;
        const int x3 = lo + 3 * len;
        Acc s0 = out[x0 - 1];
        Acc s1 = direct(x1 - 1);
        Acc s2 = direct(x2 - 1);
        Acc s3 = direct(x3 - 1);
        for (int i = 0; i < len; ++i) {
            s0 = static_cast<Acc>(s0 + in[x0 + i + rad] - in[x0 + i - rad - 1]);
            s1 = static_cast<Acc>(s1 + in[x1 + i + rad] - in[x1 + i - rad - 1]);
            s2 = static_cast<Acc>(s2 + in[x2 + i + rad] - in[x2 + i - rad - 1]);
            s3 = static_cast<Acc>(s3 + in[x3 + i + rad] - in[x3 + i - rad - 1]);
            out[x0 + i] = s0;
            out[x1 + i] = s1;
            out[x2 + i] = s2;
            out[x3 + i] = s3;
        }
        s = s3;
    }
    for (int x = lo + 4 * len; x < hi; ++x) {
        s = static_cast<Acc>(s + in[x + rad] - in[x - rad - 1]);
        out[x] = s;
    }
    for (int x = hi; x < w; ++x) {
        s = static_cast<Acc>(s + in[w - 1] - in[std::max(x - rad - 1, 0)]);
        out[x] = s;
    }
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

    // A tile side of L px gives at most 32 samples (every pixel below 32 px, else at least 2 px
    // apart), so this capacity is never exceeded, whatever the region size.
    samples_.reserve(static_cast<std::size_t>(4 * kSamplesPerTileSide * kSamplesPerTileSide));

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

Result<void> BlobDetector::detect(const cv::Mat& image, std::vector<Detection>& out) {
    return run(image, cv::Rect(0, 0, image.cols, image.rows), out);
}

Result<void> BlobDetector::detectInRegion(const cv::Mat& image, cv::Rect roi_px,
                                          std::vector<Detection>& out) {
    return run(image, roi_px, out);
}

Result<void> BlobDetector::run(const cv::Mat& image, cv::Rect roi, std::vector<Detection>& out) {
    out.clear();
    candidates_.clear();
    plane_ = cv::Mat();  // lastCoverage() must not look at an earlier frame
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

    selectChannel(image, region_);
    const bool eight_bit = depth == CV_8U;
    full_scale_ = eight_bit ? 255.0 : 65535.0;
    if (eight_bit) {
        estimateBackgroundT<unsigned char>();
    } else {
        estimateBackgroundT<unsigned short>();
    }
    findCandidates();

    for (const Candidate& c : candidates_) {
        Detection d;
        const bool ok = bandpass_   ? measureBandPass(c, d)
                        : eight_bit ? measureRadialT<unsigned char>(c, d)
                                    : measureRadialT<unsigned short>(c, d);
        if (ok)
            out.push_back(d);
    }
    mergeDuplicates(out);
    for (Detection& d : out) {
        d.position_px += PixelVec{static_cast<double>(region_.x), static_cast<double>(region_.y)};
    }
    return {};
}

void BlobDetector::selectChannel(const cv::Mat& image, cv::Rect roi) {
    const cv::Mat view = image(roi);
    if (view.channels() == 1) {
        plane_ = view;
    } else if (view.depth() == CV_8U) {
        selectChannelT<unsigned char>(view);
    } else {
        selectChannelT<unsigned short>(view);
    }
}

template <class T>
void BlobDetector::selectChannelT(const cv::Mat& view) {
    std::vector<T>* buffer = nullptr;
    if constexpr (sizeof(T) == 1) {
        buffer = &converted8_;
    } else {
        buffer = &converted16_;
    }
    const int w = view.cols;
    const int h = view.rows;
    const int ch = view.channels();
    buffer->resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    const int index = settings_.channel == Channel::Blue    ? 0
                      : settings_.channel == Channel::Green ? 1
                                                            : 2;
    for (int y = 0; y < h; ++y) {
        const T* in = view.ptr<T>(y);
        T* o = buffer->data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        if (settings_.channel == Channel::Gray) {
            // OpenCV's BGR→grey weights (0.114, 0.587, 0.299) in 14-bit fixed point.
            for (int x = 0; x < w; ++x) {
                const T* px = in + x * ch;
                const unsigned v = 1868u * px[0] + 9617u * px[1] + 4899u * px[2] + (1u << 13);
                o[x] = static_cast<T>(v >> 14);
            }
        } else {
            for (int x = 0; x < w; ++x)
                o[x] = in[x * ch + index];
        }
    }
    // plane_ views the member buffer (no copy, no allocation).
    plane_ = cv::Mat(h, w, cv::DataType<T>::type, buffer->data());
}

template <class T>
void BlobDetector::estimateBackgroundT() {
    const int w = plane_.cols;
    const int h = plane_.rows;
    const int tile = std::max(8, static_cast<int>(std::lround(settings_.background_scale_px)));
    const int gw = std::max(1, (w + tile / 2) / tile);
    const int gh = std::max(1, (h + tile / 2) / tile);
    bg_cols_ = gw;
    bg_rows_ = gh;
    background_.resize(static_cast<std::size_t>(gw * gh));

    tile_noise_.clear();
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
            float median = 0.0f;
            float mad = 0.0f;
            if constexpr (sizeof(T) == 1) {
                // 8-bit: median and MAD from a histogram, exactly what nth_element gives.
                std::array<int, 256> hist{};
                int n = 0;
                for (int y = y0 + sy / 2; y < y1; y += sy) {
                    const T* row = plane_.ptr<T>(y);
                    for (int x = x0 + sx / 2; x < x1; x += sx) {
                        ++hist[row[x]];
                        ++n;
                    }
                }
                const int m = selectFromHistogram(hist, n / 2);
                std::array<int, 256> dev{};
                dev[0] = hist[static_cast<std::size_t>(m)];
                for (int k = 1; k < 256; ++k) {
                    dev[static_cast<std::size_t>(k)] =
                        (m + k < 256 ? hist[static_cast<std::size_t>(m + k)] : 0) +
                        (m - k >= 0 ? hist[static_cast<std::size_t>(m - k)] : 0);
                }
                median = static_cast<float>(m);
                mad = static_cast<float>(selectFromHistogram(dev, n / 2));
                // Tails beyond 4 MAD (≈ 2.7 sigma) decide the automatic polarity.
                for (int v = 0; v < 256; ++v) {
                    const float d = static_cast<float>(v) - median;
                    if (d < -4.0f * mad - 1.0f)
                        dark_tail += hist[static_cast<std::size_t>(v)];
                    if (d > 4.0f * mad + 1.0f)
                        bright_tail += hist[static_cast<std::size_t>(v)];
                }
            } else {
                samples_.clear();
                for (int y = y0 + sy / 2; y < y1; y += sy) {
                    const T* row = plane_.ptr<T>(y);
                    for (int x = x0 + sx / 2; x < x1; x += sx)
                        samples_.push_back(static_cast<float>(row[x]));
                }
                auto mid = samples_.begin() + static_cast<std::ptrdiff_t>(samples_.size() / 2);
                std::nth_element(samples_.begin(), mid, samples_.end());
                median = *mid;
                for (float& s : samples_)
                    s = std::abs(s - median);
                std::nth_element(samples_.begin(), mid, samples_.end());
                mad = *mid;
                for (int y = y0 + sy / 2; y < y1; y += sy) {
                    const T* row = plane_.ptr<T>(y);
                    for (int x = x0 + sx / 2; x < x1; x += sx) {
                        const float v = static_cast<float>(row[x]) - median;
                        if (v < -4.0f * mad - 1.0f)
                            ++dark_tail;
                        if (v > 4.0f * mad + 1.0f)
                            ++bright_tail;
                    }
                }
            }
            background_[static_cast<std::size_t>(ty * gw + tx)] = median;
            tile_noise_.push_back(mad);
        }
    }
    auto mid = tile_noise_.begin() + static_cast<std::ptrdiff_t>(tile_noise_.size() / 2);
    std::nth_element(tile_noise_.begin(), mid, tile_noise_.end());
    noise_ = kMadToSigma * *mid;

    last_polarity_ = settings_.polarity;
    if (last_polarity_ == Polarity::Auto) {
        last_polarity_ = dark_tail >= bright_tail ? Polarity::Dark : Polarity::Bright;
    }
    polarity_sign_ = last_polarity_ == Polarity::Dark ? -1.0 : 1.0;
    last_threshold_ = settings_.threshold ? *settings_.threshold
                                          : std::max(settings_.threshold_sigma * noise_,
                                                     settings_.min_contrast_fraction * full_scale_);
}

float BlobDetector::backgroundAt(double x_px, double y_px) const {
    // Tile medians sit at the tile centres; bilinear in between, constant beyond.
    const double u = std::clamp((x_px + 0.5) * bg_cols_ / plane_.cols - 0.5, 0.0, bg_cols_ - 1.0);
    const double v = std::clamp((y_px + 0.5) * bg_rows_ / plane_.rows - 0.5, 0.0, bg_rows_ - 1.0);
    const int x0 = static_cast<int>(u);
    const int y0 = static_cast<int>(v);
    const int x1 = std::min(x0 + 1, bg_cols_ - 1);
    const int y1 = std::min(y0 + 1, bg_rows_ - 1);
    const double ax = u - x0;
    const double ay = v - y0;
    const auto b = [&](int x, int y) {
        return static_cast<double>(background_[static_cast<std::size_t>(y * bg_cols_ + x)]);
    };
    return static_cast<float>((1 - ay) * ((1 - ax) * b(x0, y0) + ax * b(x1, y0)) +
                              ay * ((1 - ax) * b(x0, y1) + ax * b(x1, y1)));
}

template <class T>
void BlobDetector::smoothedSignalT() {
    // Area sums of fac×fac blocks, a box of half a diameter over them (fills rings and halos,
    // so each object has one maximum at its centre, and stays small enough to separate crowded
    // neighbours), then the background subtracted. The box commutes with the subtraction
    // because the background is (piecewise) bilinear, so it is applied to integers, exactly.
    const int fac = tile_px_small_;
    const int w = plane_.cols;
    const int h = plane_.rows;
    const int sw = w / fac;
    const int sh = h / fac;
    map_cols_ = sw;
    map_rows_ = sh;
    map_.resize(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh));
    row_flags_.assign(static_cast<std::size_t>(sw) + 8, 0);
    block_sums_.resize(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh));
    for (int sy = 0; sy < sh; ++sy) {
        int* out = block_sums_.data() + static_cast<std::size_t>(sy) * sw;
        std::fill(out, out + sw, 0);
        for (int j = 0; j < fac; ++j) {
            const T* row = plane_.ptr<T>(sy * fac + j);
            if (fac == 1) {
                for (int sx = 0; sx < sw; ++sx)
                    out[sx] += row[sx];
            } else if (fac == 2) {
                for (int sx = 0; sx < sw; ++sx)
                    out[sx] += row[2 * sx] + row[2 * sx + 1];
            } else {
                for (int sx = 0; sx < sw; ++sx) {
                    int s = 0;
                    for (int i = 0; i < fac; ++i)
                        s += row[sx * fac + i];
                    out[sx] += s;
                }
            }
        }
    }

    // Background interpolation weights per column (the same bilinear as backgroundAt).
    bg_x0_.resize(static_cast<std::size_t>(sw));
    bg_ax_.resize(static_cast<std::size_t>(sw));
    for (int sx = 0; sx < sw; ++sx) {
        const double x = sx * fac + 0.5 * (fac - 1);
        const double u = std::clamp((x + 0.5) * bg_cols_ / w - 0.5, 0.0, bg_cols_ - 1.0);
        bg_x0_[static_cast<std::size_t>(sx)] = static_cast<int>(u);
        bg_ax_[static_cast<std::size_t>(sx)] = static_cast<float>(u - static_cast<int>(u));
    }
    bg_row_.resize(static_cast<std::size_t>(bg_cols_) + 1);

    const int k = oddAtLeast1(0.5 * diameter_px_ / fac);
    const int rad = k / 2;
    const float sign = static_cast<float>(polarity_sign_);
    const float inv_area = 1.0f / static_cast<float>(k * k * fac * fac);
    col_sums_.assign(static_cast<std::size_t>(sw), 0);
    col_sums2_.resize(static_cast<std::size_t>(sw));
    const auto blockRow = [&](int y) {
        return block_sums_.data() + static_cast<std::size_t>(std::clamp(y, 0, sh - 1)) * sw;
    };
    for (int j = -rad; j <= rad; ++j) {
        const int* r = blockRow(j);
        for (int x = 0; x < sw; ++x)
            col_sums_[static_cast<std::size_t>(x)] += r[x];
    }
    for (int sy = 0; sy < sh; ++sy) {
        if (sy > 0) {
            const int* add = blockRow(sy + rad);
            const int* sub = blockRow(sy - rad - 1);
            for (int x = 0; x < sw; ++x)
                col_sums_[static_cast<std::size_t>(x)] += add[x] - sub[x];
        }
        boxRow(col_sums_.data(), sw, rad, col_sums2_.data());

        const double y = sy * fac + 0.5 * (fac - 1);
        const double v = std::clamp((y + 0.5) * bg_rows_ / h - 0.5, 0.0, bg_rows_ - 1.0);
        const int y0 = static_cast<int>(v);
        const int y1 = std::min(y0 + 1, bg_rows_ - 1);
        const float ay = static_cast<float>(v - y0);
        for (int t = 0; t < bg_cols_; ++t) {
            bg_row_[static_cast<std::size_t>(t)] =
                (1.0f - ay) * background_[static_cast<std::size_t>(y0 * bg_cols_ + t)] +
                ay * background_[static_cast<std::size_t>(y1 * bg_cols_ + t)];
        }
        bg_row_[static_cast<std::size_t>(bg_cols_)] =
            bg_row_[static_cast<std::size_t>(bg_cols_ - 1)];
        float* out = map_.data() + static_cast<std::size_t>(sy) * sw;
        const float* bgr = bg_row_.data();
        for (int x = 0; x < sw; ++x) {
            const int x0 = bg_x0_[static_cast<std::size_t>(x)];
            const float ax = bg_ax_[static_cast<std::size_t>(x)];
            const float bg = bgr[x0] + ax * (bgr[x0 + 1] - bgr[x0]);
            out[x] = sign *
                     (static_cast<float>(col_sums2_[static_cast<std::size_t>(x)]) * inv_area - bg);
        }
        flagRow(sy);
        confirmPeaks(sy - peak_radius_);
    }
}

template <class T>
void BlobDetector::bandPassT() {
    // 8-bit frames with a box of up to 15 px: every sum fits 16 bits (box ≤ 15²·255, Gaussian
    // ≤ 256·255), twice as many lanes per vector instruction as 32-bit sums.
    const int k = oddAtLeast1(diameter_px_);
    if constexpr (sizeof(T) == 1) {
        if (k * k * 255 <= 65535) {
            bandPassImpl<T>(narrow_sums_);
            return;
        }
    }
    bandPassImpl<T>(block_sums_);
}

template <class T, class Acc>
void BlobDetector::bandPassImpl(std::vector<Acc>& buffer) {
    // Crocker–Grier band pass at full resolution: noise removed by a Gaussian of 1 px (the
    // binomial 1-4-6-4-1, whose variance is exactly 1), the local background by a box of one
    // diameter, both integer running sums (unsigned 16-bit sums wrap, but every true value
    // fits, so the modular result is exact). The tile background is not subtracted first:
    // both kernels are symmetric and sum to one, so they pass a (bi)linear background
    // unchanged and it cancels in the difference.
    const int w = plane_.cols;
    const int h = plane_.rows;
    map_cols_ = w;
    map_rows_ = h;
    map_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    row_flags_.assign(static_cast<std::size_t>(w) + 8, 0);
    const int k = oddAtLeast1(diameter_px_);
    const int rad = k / 2;
    const float sign = static_cast<float>(polarity_sign_);
    const float g_scale = sign / 256.0f;
    const float b_scale = sign / static_cast<float>(k * k);
    // Five rows: box column sums, Gaussian column sums, box row, Gaussian row, padded row.
    buffer.resize(static_cast<std::size_t>(5 * w + 4));
    Acc* cb = buffer.data();
    Acc* cg = cb + w;
    Acc* box_row = cg + w;
    Acc* gauss_row = box_row + w;
    Acc* eg = gauss_row + w;
    std::fill(cb, cb + w, Acc{0});
    const auto row = [&](int y) { return plane_.ptr<T>(std::clamp(y, 0, h - 1)); };
    for (int j = -rad; j <= rad; ++j) {
        const T* r = row(j);
        for (int x = 0; x < w; ++x)
            cb[x] = static_cast<Acc>(cb[x] + r[x]);
    }
    for (int y = 0; y < h; ++y) {
        if (y > 0) {
            const T* add = row(y + rad);
            const T* sub = row(y - rad - 1);
            for (int x = 0; x < w; ++x)
                cb[x] = static_cast<Acc>(cb[x] + add[x] - sub[x]);
        }
        const T* r0 = row(y - 2);
        const T* r1 = row(y - 1);
        const T* r2 = row(y);
        const T* r3 = row(y + 1);
        const T* r4 = row(y + 2);
        for (int x = 0; x < w; ++x)
            cg[x] = static_cast<Acc>(r0[x] + r4[x] + 4 * (r1[x] + r3[x]) + 6 * r2[x]);
        boxRow(cb, w, rad, box_row);
        eg[0] = cg[0];
        eg[1] = cg[0];
        std::copy(cg, cg + w, eg + 2);
        eg[w + 2] = cg[w - 1];
        eg[w + 3] = cg[w - 1];
        for (int x = 0; x < w; ++x) {
            gauss_row[x] =
                static_cast<Acc>(eg[x] + eg[x + 4] + 4 * (eg[x + 1] + eg[x + 3]) + 6 * eg[x + 2]);
        }
        float* out = map_.data() + static_cast<std::size_t>(y) * w;
        for (int x = 0; x < w; ++x) {
            out[x] = static_cast<float>(gauss_row[x]) * g_scale -
                     static_cast<float>(box_row[x]) * b_scale;
        }
        flagRow(y);
        confirmPeaks(y - peak_radius_);
    }
}

void BlobDetector::flagRow(int y) {
    // Above the floor and not below either horizontal neighbour, branch-free (it vectorises),
    // while the row just computed is in the cache; the few flagged pixels are listed.
    const int w = map_cols_;
    const float* s = map_.data() + static_cast<std::size_t>(y) * w;
    const float floor = score_min_;
    unsigned char* flags = row_flags_.data();
    flags[0] = (s[0] >= floor) & (w < 2 || s[0] >= s[1]);
    for (int x = 1; x < w - 1; ++x)
        flags[x] = (s[x] >= floor) & (s[x] >= s[x - 1]) & (s[x] >= s[x + 1]);
    if (w > 1)
        flags[w - 1] = (s[w - 1] >= floor) & (s[w - 1] >= s[w - 2]);
    for (int x0 = 0; x0 < w; x0 += 8) {
        std::uint64_t word;
        std::memcpy(&word, flags + x0, sizeof word);
        // Each set byte is 0x01; walk the set bits, first byte first.
        while (word != 0) {
            int byte = 0;
            if constexpr (std::endian::native == std::endian::little) {
                byte = std::countr_zero(word) / 8;
                word &= word - 1;
            } else {
                const int lead = std::countl_zero(word);
                byte = lead / 8;
                word ^= std::uint64_t{1} << (63 - lead);
            }
            if (x0 + byte < w)
                peaks_.push_back({x0 + byte, y});
        }
    }
}

void BlobDetector::findCandidates() {
    const bool eight_bit = plane_.depth() == CV_8U;
    const int f = bandpass_ ? 1 : std::min(factor_, std::min(plane_.cols, plane_.rows) / 3);
    const int fac = std::max(1, f);
    tile_px_small_ = fac;
    // The smoothed map of an object that just reaches the threshold everywhere is ≈ half of
    // it at the centre (disc area over box area, minus the halo); below that it is noise.
    score_min_ = static_cast<float>(0.3 * last_threshold_);
    peak_radius_ = std::max(1, static_cast<int>(std::lround(0.5 * separation_px_ / fac)));
    peaks_.clear();
    {
        // Candidates are map pixels and the pending peaks are at most the map rows within the
        // separation: those bounds are reserved once per map size, so the buffers never grow
        // in steady state, however the scene changes.
        const std::size_t cols = static_cast<std::size_t>(plane_.cols / fac);
        const std::size_t rows = static_cast<std::size_t>(plane_.rows / fac);
        peaks_.reserve(cols * static_cast<std::size_t>(peak_radius_ + 1));
        candidates_.reserve(cols * rows);
    }
    if (bandpass_) {
        if (eight_bit) {
            bandPassT<unsigned char>();
        } else {
            bandPassT<unsigned short>();
        }
    } else if (eight_bit) {
        smoothedSignalT<unsigned char>();
    } else {
        smoothedSignalT<unsigned short>();
    }

    confirmPeaks(map_rows_ - 1);
}

void BlobDetector::confirmPeaks(int last_row) {
    // Local maxima over the minimum separation (a dilation, evaluated only at the flagged
    // pixels, a small part of the frame). Called by the map producers as soon as the rows
    // within the separation below a peak exist, so the rows it reads are still in the cache.
    const int r = peak_radius_;
    const int fac = tile_px_small_;
    const int w = map_cols_;
    const int h = map_rows_;
    const float* m = map_.data();
    std::size_t done = 0;
    for (; done < peaks_.size(); ++done) {
        const int x = peaks_[done].x;
        const int y = peaks_[done].y;
        if (y > last_row)
            break;
        const float* s = m + static_cast<std::size_t>(y) * w;
        const float v = s[x];
        if ((y > 0 && s[x - w] > v) || (y + 1 < h && s[x + w] > v))
            continue;
        // Rows nearest first: a larger pixel is most likely close by.
        const int x_lo = std::max(0, x - r);
        const int x_hi = std::min(w - 1, x + r);
        const auto rowLarger = [&](int yy) {
            if (yy < 0 || yy >= h)
                return false;
            const float* q = m + static_cast<std::size_t>(yy) * w;
            bool any = false;
            for (int xx = x_lo; xx <= x_hi; ++xx)
                any |= q[xx] > v;
            return any;
        };
        bool larger = false;
        for (int dy = 0; dy <= r && !larger; ++dy)
            larger = rowLarger(y - dy) || (dy > 0 && rowLarger(y + dy));
        if (larger)
            continue;
        candidates_.push_back({x * fac + fac / 2, y * fac + fac / 2, v});
    }
    // Only the rows still waiting for their lower neighbours stay (at most peak_radius_ + 1).
    peaks_.erase(peaks_.begin(), peaks_.begin() + static_cast<std::ptrdiff_t>(done));
}

bool BlobDetector::regionArea(const float* window, int stride, int ww, int wh, int cx0, int cy0,
                              float thr, double& area) {
    // Connected region above threshold, grown from the candidate itself when it is above the
    // threshold (it is the maximum of its neighbourhood), else from the strongest pixel near it.
    int sx = -1;
    int sy = -1;
    if (window[static_cast<std::ptrdiff_t>(cy0) * stride + cx0] >= thr) {
        sx = cx0;
        sy = cy0;
    } else {
        const int seed_r = std::max(1, static_cast<int>(std::lround(0.5 * diameter_px_)));
        float seed_v = thr;
        for (int y = std::max(0, cy0 - seed_r); y <= std::min(wh - 1, cy0 + seed_r); ++y) {
            const float* row = window + static_cast<std::ptrdiff_t>(y) * stride;
            for (int x = std::max(0, cx0 - seed_r); x <= std::min(ww - 1, cx0 + seed_r); ++x) {
                if (row[x] >= seed_v) {
                    seed_v = row[x];
                    sx = x;
                    sy = y;
                }
            }
        }
        if (sx < 0)
            return false;
    }
    // Visited flags padded by one pixel marked visited, so the fill needs no bounds checks;
    // the stack holds (padded index, window index) pairs, so it needs no divisions either.
    const int pw = ww + 2;
    const int ph = wh + 2;
    const std::size_t n = static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph);
    visited_.assign(n, 0);
    unsigned char* seen = visited_.data();
    std::fill(seen, seen + pw, 1);
    std::fill(seen + (ph - 1) * pw, seen + n, 1);
    for (int y = 1; y < ph - 1; ++y) {
        seen[y * pw] = 1;
        seen[y * pw + pw - 1] = 1;
    }
    // At most n pixels are ever pushed (each once): a raw stack in a buffer of that size.
    if (stack_.size() < 2 * n)
        stack_.resize(2 * n);
    int* const stack = stack_.data();
    int top = 0;
    const int seed_p = (sy + 1) * pw + sx + 1;
    seen[seed_p] = 1;
    stack[top++] = seed_p;
    stack[top++] = sy * stride + sx;
    int count = 0;
    const int pad_offsets[4] = {-1, 1, -pw, pw};
    const int win_offsets[4] = {-1, 1, -stride, stride};
    while (top > 0) {
        const int w_i = stack[--top];
        const int p = stack[--top];
        ++count;
        for (int k = 0; k < 4; ++k) {
            const int q = p + pad_offsets[k];
            if (seen[q])
                continue;
            seen[q] = 1;
            const int wq = w_i + win_offsets[k];
            if (window[wq] >= thr) {
                stack[top++] = q;
                stack[top++] = wq;
            }
        }
    }
    area = count;
    return true;
}

bool BlobDetector::measureBandPass(const Candidate& c, Detection& d) {
    // Works on the band-pass map in place (no window copy).
    const int w = map_cols_;
    const int h = map_rows_;
    const int half = static_cast<int>(std::ceil(0.5 * diameter_px_)) + 2;
    const cv::Rect win =
        cv::Rect(c.x_px - half, c.y_px - half, 2 * half + 1, 2 * half + 1) & cv::Rect(0, 0, w, h);
    if (win.width < 3 || win.height < 3)
        return false;
    // The band pass keeps about half the contrast of a small object.
    const float thr = static_cast<float>(0.5 * last_threshold_);
    double area = 0.0;
    const float* base = map_.data() + static_cast<std::size_t>(win.y) * w + win.x;
    if (!regionArea(base, w, win.width, win.height, c.x_px - win.x, c.y_px - win.y, thr, area))
        return false;
    const double eq_diameter = 2.0 * std::sqrt(area / kPi);
    if (eq_diameter < min_diameter_px_ || eq_diameter > max_diameter_px_)
        return false;

    // trackpy's refine: the centroid in a circular mask of radius diameter/2 around an integer
    // centre, which moves by one pixel while the centroid is more than 0.6 px off. Starts from
    // the candidate (the band-pass maximum), not from the region's centroid: two touching
    // objects share one region but have two maxima. Mass, size and eccentricity come from
    // the same final mask.
    const int r = mask_r_px_;
    const int side = 2 * r + 1;
    int ix = c.x_px;
    int iy = c.y_px;
    double m = 0, mx = 0, my = 0, r2 = 0, c2 = 0, s2 = 0;
    for (int it = 0; it < kMaxRefineIterations; ++it) {
        m = mx = my = r2 = c2 = s2 = 0;
        for (int dy = -r; dy <= r; ++dy) {
            const int y = iy + dy;
            if (y < 0 || y >= h)
                continue;
            const int hw = mask_half_width_[static_cast<std::size_t>(dy + r)];
            const int dx_lo = std::max(-hw, -ix);
            const int dx_hi = std::min(hw, w - 1 - ix);
            const float* row = map_.data() + static_cast<std::size_t>(y) * w + ix;
            const float* cos2 = mask_cos2_.data() + (dy + r) * side + r;
            const float* sin2 = mask_sin2_.data() + (dy + r) * side + r;
            float rm = 0, rmx = 0, rr2 = 0, rc2 = 0, rs2 = 0;
            for (int dx = dx_lo; dx <= dx_hi; ++dx) {
                const float v = std::max(0.0f, row[dx]);
                rm += v;
                rmx += v * static_cast<float>(dx);
                rr2 += v * static_cast<float>(dx * dx);
                rc2 += v * cos2[dx];
                rs2 += v * sin2[dx];
            }
            m += rm;
            mx += rmx;
            my += static_cast<double>(rm) * dy;
            r2 += rr2 + static_cast<double>(rm) * dy * dy;
            c2 += rc2;
            s2 += rs2;
        }
        if (m <= 0)
            return false;
        const double ox = mx / m;
        const double oy = my / m;
        const int step_x = (ox > kShiftThreshold_px) - (ox < -kShiftThreshold_px);
        const int step_y = (oy > kShiftThreshold_px) - (oy < -kShiftThreshold_px);
        const int nx = std::clamp(ix + step_x, 0, w - 1);
        const int ny = std::clamp(iy + step_y, 0, h - 1);
        if ((nx == ix && ny == iy) || it + 1 == kMaxRefineIterations)
            break;
        ix = nx;
        iy = ny;
    }
    const double ox = mx / m;
    const double oy = my / m;
    const double ex = ix + ox;
    const double ey = iy + oy;
    const double max_shift = 0.75 * diameter_px_;
    if ((ex - c.x_px) * (ex - c.x_px) + (ey - c.y_px) * (ey - c.y_px) > max_shift * max_shift)
        return false;
    if (m < settings_.min_mass)
        return false;
    const double ecc = std::hypot(c2, s2) / m;
    if (ecc > settings_.max_eccentricity)
        return false;
    d.position_px = PixelVec{ex, ey};
    d.area_px = area;
    d.mass = m;
    // Radius of gyration about the centroid (the mask's second moment minus the offset²).
    d.size_px = std::sqrt(std::max(0.0, r2 / m - (ox * ox + oy * oy)));
    d.eccentricity = ecc;
    // The centre is the centroid here, so the centroid offset carries no cap information.
    d.cap_direction.reset();
    return true;
}

template <class T>
bool BlobDetector::measureRadialT(const Candidate& c, Detection& d) {
    // The window holds the object and its halo; measurements use discs around the estimate
    // so that the result does not depend on where the window happens to be cut.
    const int half = static_cast<int>(std::ceil(0.75 * diameter_px_)) + 1;
    const cv::Rect win = cv::Rect(c.x_px - half, c.y_px - half, 2 * half + 1, 2 * half + 1) &
                         cv::Rect(0, 0, plane_.cols, plane_.rows);
    if (win.width < 3 || win.height < 3)
        return false;
    const int ww = win.width;
    const int wh = win.height;
    const std::size_t n = static_cast<std::size_t>(ww) * static_cast<std::size_t>(wh);
    window_.resize(n);
    const float bg = backgroundAt(c.x_px, c.y_px);
    const float sign = static_cast<float>(polarity_sign_);
    for (int y = 0; y < wh; ++y) {
        const T* in = plane_.ptr<T>(win.y + y) + win.x;
        float* o = window_.data() + static_cast<std::size_t>(y) * ww;
        for (int x = 0; x < ww; ++x)
            o[x] = sign * (static_cast<float>(in[x]) - bg);
    }
    const auto at = [&](int x, int y) { return window_[static_cast<std::size_t>(y * ww + x)]; };

    const int cx0 = c.x_px - win.x;
    const int cy0 = c.y_px - win.y;
    double area = 0.0;
    if (!regionArea(window_.data(), ww, ww, wh, cx0, cy0, static_cast<float>(last_threshold_),
                    area))
        return false;
    const double eq_diameter = 2.0 * std::sqrt(area / kPi);
    if (eq_diameter < min_diameter_px_ || eq_diameter > max_diameter_px_)
        return false;

    // Start from the candidate (the smoothed maximum), not from the region's centroid: two
    // touching objects share one region but have two maxima.
    double ex = cx0;
    double ey = cy0;
    const double r_mask = std::max(1.0, std::floor(0.5 * diameter_px_));
    const double r_mask2 = r_mask * r_mask;

    // Radial symmetry: gradients at the corners between pixels (Roberts cross), smoothed by
    // 3×3; the centre minimises the squared distance to all gradient lines, weighted by
    // |∇I|² (the edges, where the position information is, dominate; flat noisy areas do
    // not). With that weight the normal equations need no square root: for a gradient (gx,gy)
    // at p the line's terms are gy², −gx·gy, gx² and gy(gy·px − gx·py), gx(gx·py − gy·px).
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
    // The smoothed gradients overwrite the raw ones (rows 1..gh-2, columns 1..gw-2).
    for (int y = 1; y < gh - 1; ++y) {
        const std::size_t o = static_cast<std::size_t>(y) * gw;
        for (int x = 1; x < gw - 1; ++x) {
            grad_x_[o + x] = row_sum_x_[o - gw + x] + row_sum_x_[o + x] + row_sum_x_[o + gw + x];
            grad_y_[o + x] = row_sum_y_[o - gw + x] + row_sum_y_[o + x] + row_sum_y_[o + gw + x];
        }
    }
    const double r_fit = settings_.radial_outer_fraction * diameter_px_ + 1.0;
    const double r_inner = settings_.radial_inner_fraction * diameter_px_;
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
    if (!(std::isfinite(ex) && std::isfinite(ey)))
        return false;
    if (std::hypot(ex - cx0, ey - cy0) > 0.75 * diameter_px_)
        return false;

    // Moments about the centre (trackpy's mass, size and eccentricity).
    double mass = 0, r2 = 0, c2 = 0, s2 = 0, mx = 0, my = 0;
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

void BlobDetector::mergeDuplicates(std::vector<Detection>& out) {
    // Two refined detections closer than half the separation are one object seen twice (a
    // plateau or a ring with several maxima): keep the one with more mass. A sweep in y
    // order compares only the neighbours within that distance.
    const std::size_t n = out.size();
    if (n < 2)
        return;
    // Sized like the caller's vector, so they grow only when it does.
    order_.reserve(out.capacity());
    removed_.reserve(out.capacity());
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
        return out[static_cast<std::size_t>(a)].position_px.y <
               out[static_cast<std::size_t>(b)].position_px.y;
    });
    removed_.assign(n, 0);
    const double half = 0.5 * separation_px_;
    const double sep2 = half * half;
    for (std::size_t a = 0; a < n; ++a) {
        const auto i = static_cast<std::size_t>(order_[a]);
        if (removed_[i])
            continue;
        for (std::size_t b = a + 1; b < n; ++b) {
            const auto j = static_cast<std::size_t>(order_[b]);
            if (out[j].position_px.y - out[i].position_px.y >= half)
                break;
            if (removed_[j])
                continue;
            if ((out[i].position_px - out[j].position_px).squaredNorm() < sep2) {
                if (out[j].mass > out[i].mass) {
                    removed_[i] = 1;
                    break;
                }
                removed_[j] = 1;
            }
        }
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!removed_[i]) {
            if (kept != i)
                out[kept] = out[i];
            ++kept;
        }
    }
    out.resize(kept);
}

double BlobDetector::lastCoverage(PixelVec centre_px, double radius_px) const {
    if (plane_.empty())
        return 0.0;
    const double cx = centre_px.x - region_.x;
    const double cy = centre_px.y - region_.y;
    const int y_lo = std::max(0, static_cast<int>(std::floor(cy - radius_px)));
    const int y_hi = std::min(plane_.rows - 1, static_cast<int>(std::ceil(cy + radius_px)));
    const int x_lo = std::max(0, static_cast<int>(std::floor(cx - radius_px)));
    const int x_hi = std::min(plane_.cols - 1, static_cast<int>(std::ceil(cx + radius_px)));
    const double r2 = radius_px * radius_px;
    long inside = 0;
    long above = 0;
    for (int y = y_lo; y <= y_hi; ++y) {
        for (int x = x_lo; x <= x_hi; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r2)
                continue;
            ++inside;
            const double p = plane_.depth() == CV_8U ? plane_.at<unsigned char>(y, x)
                                                     : plane_.at<unsigned short>(y, x);
            if (polarity_sign_ * (p - backgroundAt(x, y)) >= last_threshold_)
                ++above;
        }
    }
    return inside > 0 ? static_cast<double>(above) / static_cast<double>(inside) : 0.0;
}

}  // namespace microsteer::vision
