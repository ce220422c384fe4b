#include "microsteer/vision/detector/PeakFinder.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace microsteer::vision {

void PeakFinder::begin(int cols, int rows, float floor, int radius, int keep_begin, int keep_end) {
    floor_ = floor;
    radius_ = radius;
    keep_begin_ = keep_begin;
    keep_end_ = keep_end;
    pending_.clear();
    // Candidates are map pixels and the pending ones are at most the map rows within the
    // separation: those bounds are reserved once per map size, so the buffers never grow in
    // steady state, however the scene changes.
    const auto c = static_cast<std::size_t>(cols);
    pending_.reserve(c * static_cast<std::size_t>(radius_ + 1));
    candidates_.reserve(c * static_cast<std::size_t>(rows));
}

void PeakFinder::flagRow(const CandidateMap& map, int y) {
    // Above the floor and not below either horizontal neighbour, while the row just computed is
    // in the cache; the few flagged pixels are listed in raster order. Four columns at a time
    // with SSE2 (baseline x86-64): the same comparisons, as a bit mask that is usually zero.
    const int w = map.cols;
    const float* s = map.row(y);
    const float floor = floor_;
    const auto flagged = [&](int x) {
        return s[x] >= floor && (x == 0 || s[x] >= s[x - 1]) && (x == w - 1 || s[x] >= s[x + 1]);
    };
    if (w > 0 && flagged(0))
        pending_.push_back({0, y});
    int x = 1;
#if defined(__SSE2__)
    const __m128 f = _mm_set1_ps(floor);
    for (; x + 4 <= w - 1; x += 4) {
        const __m128 v = _mm_loadu_ps(s + x);
        const __m128 above = _mm_cmpge_ps(v, f);
        if (_mm_movemask_ps(above) == 0)
            continue;
        const __m128 left = _mm_cmpge_ps(v, _mm_loadu_ps(s + x - 1));
        const __m128 right = _mm_cmpge_ps(v, _mm_loadu_ps(s + x + 1));
        unsigned bits =
            static_cast<unsigned>(_mm_movemask_ps(_mm_and_ps(above, _mm_and_ps(left, right))));
        while (bits != 0) {
            pending_.push_back({x + std::countr_zero(bits), y});
            bits &= bits - 1;
        }
    }
#endif
    for (; x < w; ++x) {
        if (flagged(x))
            pending_.push_back({x, y});
    }
}

void PeakFinder::confirm(const CandidateMap& map, int last_row) {
    // Local maxima over the minimum separation (a dilation, evaluated only at the flagged
    // pixels, a small part of the frame), once the rows within the separation below a flagged
    // pixel exist, so the rows it reads are still in the cache.
    const int r = radius_;
    const int fac = map.factor;
    const int w = map.cols;
    const int h = map.rows;
    const float* m = map.values.data();
    std::size_t done = 0;
    for (; done < pending_.size(); ++done) {
        const int x = pending_[done].x;
        const int y = pending_[done].y;
        if (y > last_row)
            break;
        if (y < keep_begin_ || y >= keep_end_)
            continue;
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
        candidates_.push_back({x * fac + fac / 2, (y + map.first_row) * fac + fac / 2, v});
    }
    // Only the rows still waiting for their lower neighbours stay (at most radius + 1).
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(done));
}

}  // namespace microsteer::vision
