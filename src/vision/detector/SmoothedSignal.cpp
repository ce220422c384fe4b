#include "microsteer/vision/detector/SmoothedSignal.h"

#include <algorithm>
#include <type_traits>

#include "RunningSums.h"

namespace microsteer::vision {

namespace {

// Up to this horizontal radius a direct sum of shifted rows beats the running sum.
constexpr int kDirectBoxMaxRadius = 4;

// The block sums of one map row: `fac` plane rows from `first`, each block fac × fac.
template <class T, class Acc>
void blockRow(const cv::Mat& plane, int first, int fac, int sw, Acc* col_acc, Acc* out) {
    const int w = sw * fac;
    if constexpr (std::is_floating_point_v<T>) {
        // Float data keep the order of the additions they always had (double sums are not
        // associative): row by row, each block's pixels summed first.
        std::fill(out, out + sw, Acc{0});
        for (int j = 0; j < fac; ++j) {
            const T* row = plane.ptr<T>(first + j);
            for (int sx = 0; sx < sw; ++sx) {
                Acc s = 0;
                for (int i = 0; i < fac; ++i)
                    s += row[sx * fac + i];
                out[sx] += s;
            }
        }
    } else {
        // Integers: whole rows added first (contiguous, vectorised), reduced across once.
        const T* r0 = plane.ptr<T>(first);
        if (fac == 1) {
            for (int x = 0; x < w; ++x)
                out[x] = static_cast<Acc>(r0[x]);
            return;
        }
        for (int x = 0; x < w; ++x)
            col_acc[x] = static_cast<Acc>(r0[x]);
        for (int j = 1; j < fac; ++j) {
            const T* row = plane.ptr<T>(first + j);
            for (int x = 0; x < w; ++x)
                col_acc[x] = static_cast<Acc>(col_acc[x] + row[x]);
        }
        if (fac == 2) {
            for (int sx = 0; sx < sw; ++sx)
                out[sx] = static_cast<Acc>(col_acc[2 * sx] + col_acc[2 * sx + 1]);
        } else {
            for (int sx = 0; sx < sw; ++sx) {
                Acc s = 0;
                for (int i = 0; i < fac; ++i)
                    s = static_cast<Acc>(s + col_acc[sx * fac + i]);
                out[sx] = s;
            }
        }
    }
}

// out[x] = Σ in[x − rad .. x + rad]; `in` is padded by rad replicated values on either side.
template <class Acc>
void directBoxRow(const Acc* in, int w, int rad, Acc* out) {
    if (rad == 1) {
        for (int x = 0; x < w; ++x)
            out[x] = static_cast<Acc>(in[x - 1] + in[x] + in[x + 1]);
        return;
    }
    for (int x = 0; x < w; ++x)
        out[x] = in[x - rad];
    for (int i = -rad + 1; i <= rad; ++i) {
        for (int x = 0; x < w; ++x)
            out[x] = static_cast<Acc>(out[x] + in[x + i]);
    }
}

}  // namespace

int SmoothedSignal::boxRadius(int factor, double diameter_px) {
    return running_sums::oddAtLeast1(0.5 * diameter_px / factor) / 2;
}

void SmoothedSignal::compute(const cv::Mat& plane, int factor, double diameter_px, float sign,
                             const BackgroundEstimator& background, CandidateMap& map,
                             PeakFinder& peaks) {
    compute(plane, factor, diameter_px, sign, background, 0, plane.rows / factor, map, peaks);
}

void SmoothedSignal::compute(const cv::Mat& plane, int factor, double diameter_px, float sign,
                             const BackgroundEstimator& background, int first_row, int end_row,
                             CandidateMap& map, PeakFinder& peaks) {
    switch (plane.depth()) {
        case CV_8U: {
            // Every sum fits 16 bits when the box of (factor·k)² pixels of 255 does.
            const int span = factor * running_sums::oddAtLeast1(0.5 * diameter_px / factor);
            if (span * span * 255 <= 65535) {
                computeT<unsigned char>(plane, factor, diameter_px, sign, background, first_row,
                                        end_row, map, peaks, narrow_sums_);
            } else {
                computeT<unsigned char>(plane, factor, diameter_px, sign, background, first_row,
                                        end_row, map, peaks, int_sums_);
            }
            break;
        }
        case CV_16U:
            computeT<unsigned short>(plane, factor, diameter_px, sign, background, first_row,
                                     end_row, map, peaks, int_sums_);
            break;
        default:
            computeT<float>(plane, factor, diameter_px, sign, background, first_row, end_row, map,
                            peaks, double_sums_);
            break;
    }
}

template <class T, class Acc>
void SmoothedSignal::computeT(const cv::Mat& plane, int factor, double diameter_px, float sign,
                              const BackgroundEstimator& background, int first_row, int end_row,
                              CandidateMap& map, PeakFinder& peaks, std::vector<Acc>& sums) {
    const int fac = factor;
    const int w = plane.cols;
    const int h = plane.rows;
    const int sw = w / fac;
    const int sh = h / fac;
    map.resize(sw, end_row - first_row, fac);
    map.first_row = first_row;
    const int k = running_sums::oddAtLeast1(0.5 * diameter_px / fac);
    const int rad = k / 2;
    const float inv_area = 1.0f / static_cast<float>(k * k * fac * fac);
    constexpr bool kExactSums = !std::is_floating_point_v<T>;
    const bool direct_box = kExactSums && rad <= kDirectBoxMaxRadius;

    // The ring holds the block rows from the one leaving the vertical box to the one entering.
    int ring_rows = 1;
    while (ring_rows < 2 * rad + 2)
        ring_rows *= 2;
    const std::size_t row = static_cast<std::size_t>(sw);
    sums.resize(static_cast<std::size_t>(ring_rows) * row + static_cast<std::size_t>(w) + 3 * row +
                2 * static_cast<std::size_t>(rad));
    Acc* const ring = sums.data();
    Acc* const col_acc = ring + static_cast<std::size_t>(ring_rows) * row;
    Acc* const col_sums = col_acc + w + rad;  // padded by rad on either side
    Acc* const boxed = col_sums + row + rad;
    int next_block = std::max(0, first_row - rad);
    const auto block = [&](int y) {
        y = std::clamp(y, 0, sh - 1);
        for (; next_block <= y; ++next_block) {
            blockRow<T>(plane, next_block * fac, fac, sw, col_acc,
                        ring + static_cast<std::size_t>(next_block & (ring_rows - 1)) * row);
        }
        return static_cast<const Acc*>(ring + static_cast<std::size_t>(y & (ring_rows - 1)) * row);
    };

    prepareBackground(background, sw, fac, w);
    std::fill(col_sums, col_sums + sw, Acc{0});
    for (int j = -rad; j <= rad; ++j) {
        const Acc* r = block(first_row + j);
        for (int x = 0; x < sw; ++x)
            col_sums[x] = static_cast<Acc>(col_sums[x] + r[x]);
    }
    const int bg_cols = background.tileCols();
    for (int sy = first_row; sy < end_row; ++sy) {
        if (sy > first_row) {
            const Acc* add = block(sy + rad);
            const Acc* sub = block(sy - rad - 1);
            for (int x = 0; x < sw; ++x)
                col_sums[x] = static_cast<Acc>(col_sums[x] + (add[x] - sub[x]));
        }
        if (direct_box) {
            for (int i = 1; i <= rad; ++i) {
                col_sums[-i] = col_sums[0];
                col_sums[sw - 1 + i] = col_sums[sw - 1];
            }
            directBoxRow(col_sums, sw, rad, boxed);
        } else {
            running_sums::boxRow(col_sums, sw, rad, boxed);
        }
        const float* bg = backgroundTileRow(background, sy, fac, h);
        float* out = map.row(sy - first_row);
        for (int t = 0; t < bg_cols; ++t) {
            const float b0 = bg[t];
            const float db = bg[t + 1] - bg[t];
            const int x1 = bg_seg_begin_[static_cast<std::size_t>(t) + 1];
            for (int x = bg_seg_begin_[static_cast<std::size_t>(t)]; x < x1; ++x) {
                const float b = b0 + bg_ax_[static_cast<std::size_t>(x)] * db;
                out[x] = sign * (static_cast<float>(boxed[x]) * inv_area - b);
            }
        }
        peaks.rowDone(map, sy - first_row);
    }
}

void SmoothedSignal::prepareBackground(const BackgroundEstimator& background, int sw, int factor,
                                       int w) {
    // The same bilinear weights as BackgroundEstimator::at, in float; the tile column each map
    // column starts from only grows along the row, so the columns form stretches.
    const int bg_cols = background.tileCols();
    bg_ax_.resize(static_cast<std::size_t>(sw));
    bg_seg_begin_.assign(static_cast<std::size_t>(bg_cols) + 1, sw);
    int t = 0;
    for (int sx = 0; sx < sw; ++sx) {
        const double x = sx * factor + 0.5 * (factor - 1);
        const double u = std::clamp((x + 0.5) * bg_cols / w - 0.5, 0.0, bg_cols - 1.0);
        const int x0 = static_cast<int>(u);
        bg_ax_[static_cast<std::size_t>(sx)] = static_cast<float>(u - x0);
        for (; t <= x0; ++t)
            bg_seg_begin_[static_cast<std::size_t>(t)] = sx;
    }
    bg_row_.resize(static_cast<std::size_t>(bg_cols) + 1);
}

const float* SmoothedSignal::backgroundTileRow(const BackgroundEstimator& background, int sy,
                                               int factor, int h) {
    // Bilinear between the tile rows in y; the x part is done per stretch by the caller.
    const int bg_cols = background.tileCols();
    const int bg_rows = background.tileRows();
    const double y = sy * factor + 0.5 * (factor - 1);
    const double v = std::clamp((y + 0.5) * bg_rows / h - 0.5, 0.0, bg_rows - 1.0);
    const int y0 = static_cast<int>(v);
    const int y1 = std::min(y0 + 1, bg_rows - 1);
    const float ay = static_cast<float>(v - y0);
    for (int t = 0; t < bg_cols; ++t) {
        bg_row_[static_cast<std::size_t>(t)] =
            (1.0f - ay) * background.tile(t, y0) + ay * background.tile(t, y1);
    }
    bg_row_[static_cast<std::size_t>(bg_cols)] = bg_row_[static_cast<std::size_t>(bg_cols - 1)];
    return bg_row_.data();
}

}  // namespace microsteer::vision
