// The candidates are exactly the local maxima over the separation window above the floor,
// whatever the order in which the rows arrive: checked against a brute-force dilation, and at
// every column of narrow rows (the edge columns and the SSE2 blocks are flagged apart).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "microsteer/vision/detector/PeakFinder.h"

namespace microsteer::vision {
namespace {

CandidateMap randomMap(int cols, int rows, int factor, int levels, unsigned seed) {
    CandidateMap map;
    map.resize(cols, rows, factor);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> v(0, levels - 1);
    // Quantised values make plateaus, where ties must be handled as the dilation does.
    for (float& x : map.values)
        x = static_cast<float>(v(rng)) - 0.3f * levels;
    return map;
}

std::vector<Candidate> bruteForce(const CandidateMap& map, float floor, int r) {
    std::vector<Candidate> out;
    for (int y = 0; y < map.rows; ++y) {
        for (int x = 0; x < map.cols; ++x) {
            const float v = map.row(y)[x];
            if (v < floor)
                continue;
            bool larger = false;
            for (int yy = std::max(0, y - r); yy <= std::min(map.rows - 1, y + r); ++yy)
                for (int xx = std::max(0, x - r); xx <= std::min(map.cols - 1, x + r); ++xx)
                    larger |= map.row(yy)[xx] > v;
            if (!larger)
                out.push_back(
                    {x * map.factor + map.factor / 2, y * map.factor + map.factor / 2, v});
        }
    }
    return out;
}

std::vector<Candidate> rowByRow(const CandidateMap& map, float floor, int r) {
    PeakFinder peaks;
    peaks.begin(map.cols, map.rows, floor, r);
    for (int y = 0; y < map.rows; ++y)
        peaks.rowDone(map, y);
    peaks.end(map);
    return peaks.candidates();
}

TEST(PeakFinder, EqualsTheBruteForceDilation) {
    int total = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
        const int cols = 5 + static_cast<int>(seed * 7 % 60);  // odd and even widths, 5..64
        const int rows = 3 + static_cast<int>(seed * 5 % 40);
        const int r = 1 + static_cast<int>(seed % 4);
        const int factor = 1 + static_cast<int>(seed % 3);
        const CandidateMap map = randomMap(cols, rows, factor, seed % 2 ? 6 : 1000, seed);
        const float floor = 0.0f;
        const std::vector<Candidate> expected = bruteForce(map, floor, r);
        const std::vector<Candidate> got = rowByRow(map, floor, r);
        ASSERT_EQ(got.size(), expected.size()) << "seed " << seed;
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].x_px, expected[i].x_px) << "seed " << seed;
            EXPECT_EQ(got[i].y_px, expected[i].y_px) << "seed " << seed;
            EXPECT_EQ(got[i].score, expected[i].score) << "seed " << seed;
        }
        total += static_cast<int>(got.size());
    }
    EXPECT_GT(total, 100);  // the maps really have peaks
}

TEST(PeakFinder, NothingBelowTheFloor) {
    CandidateMap map;
    map.resize(20, 10, 1);
    for (float& v : map.values)
        v = -1.0f;
    map.row(4)[7] = 2.0f;
    map.row(6)[15] = 0.5f;
    const std::vector<Candidate> got = rowByRow(map, 1.0f, 2);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].x_px, 7);
    EXPECT_EQ(got[0].y_px, 4);
}

TEST(PeakFinder, OnePeakAtEveryColumnOfNarrowAndWideRows) {
    // Rows of 1..13 columns: the first and last column, the four-column blocks and the columns
    // after the last whole block are flagged by different code; each must find its peak.
    for (int cols = 1; cols <= 13; ++cols) {
        for (int px = 0; px < cols; ++px) {
            CandidateMap map;
            map.resize(cols, 3, 1);
            for (float& v : map.values)
                v = 0.5f;  // below the floor, and a plateau
            map.row(1)[px] = 2.0f;
            const std::vector<Candidate> got = rowByRow(map, 1.0f, 1);
            ASSERT_EQ(got.size(), 1u) << cols << " columns, peak at " << px;
            EXPECT_EQ(got[0].x_px, px);
            EXPECT_EQ(got[0].y_px, 1);
        }
    }
}

TEST(PeakFinder, BeginClearsTheLastMap) {
    const CandidateMap map = randomMap(30, 20, 1, 1000, 3);
    PeakFinder peaks;
    for (int pass = 0; pass < 2; ++pass) {
        peaks.clear();
        peaks.begin(map.cols, map.rows, 0.0f, 2);
        for (int y = 0; y < map.rows; ++y)
            peaks.rowDone(map, y);
        peaks.end(map);
    }
    EXPECT_EQ(peaks.candidates().size(), bruteForce(map, 0.0f, 2).size());
}

}  // namespace
}  // namespace microsteer::vision
