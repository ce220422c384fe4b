#include "microsteer/vision/detector/PeakFinder.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

namespace microsteer::vision {

void PeakFinder::begin(int cols, int rows, float floor, int radius, int keep_begin, int keep_end) {
    floor_ = floor;
    radius_ = radius;
    keep_begin_ = keep_begin;
    keep_end_ = keep_end;
    pending_.clear();
    // Candidates are map pixels and the pending ones are at most the map rows within the
    // separation: those bounds are reserved once per map size, so the buffers never grow in
    // steady state, however the scene changes. The flags are padded to whole 8-byte words.
    const auto c = static_cast<std::size_t>(cols);
    pending_.reserve(c * static_cast<std::size_t>(radius_ + 1));
    candidates_.reserve(c * static_cast<std::size_t>(rows));
    row_flags_.assign(c + 8, 0);
}

void PeakFinder::flagRow(const CandidateMap& map, int y) {
    // Above the floor and not below either horizontal neighbour, branch-free (it vectorises),
    // while the row just computed is in the cache; the few flagged pixels are listed.
    const int w = map.cols;
    const float* s = map.row(y);
    const float floor = floor_;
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
                pending_.push_back({x0 + byte, y});
        }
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
