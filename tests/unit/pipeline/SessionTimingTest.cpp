#include "microsteer/pipeline/SessionTiming.h"

#include <gtest/gtest.h>

#include <chrono>

namespace microsteer::pipeline {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;

// Frames every 5 ms of source time, commanded 5 ms apart in wall time, unless a test says so.
struct FakeSession {
    SessionTiming timing;
    SteadyTime wall{};
    std::uint64_t sequence{0};

    void frame(double latency_ms, SteadyClock::duration wall_step = milliseconds(5),
               std::uint64_t sequence_step = 1) {
        sequence += sequence_step;
        wall += wall_step;
        timing.add(sequence, static_cast<double>(sequence) * 0.005, wall, latency_ms);
    }
};

TEST(SessionTiming, TailQuantileCountsEveryFrameNotARecentWindow) {
    FakeSession s;
    // 100 000 frames: 0.1 % of them (100) at 7 ms, early in the session, the rest at 0.2 ms.
    for (int i = 0; i < 100; ++i)
        s.frame(7.0);
    for (int i = 0; i < 99'900; ++i)
        s.frame(0.2);
    const SessionTimingFigures f = s.timing.figures();
    EXPECT_EQ(f.frames, 100'000u);
    EXPECT_DOUBLE_EQ(f.latency_ms_max, 7.0);
    // Exactly 0.1 % above 0.2 ms: the 99.9th percentile is the 0.2 ms bin (1 % wide)...
    EXPECT_GE(f.latency_ms_p999, 0.2);
    EXPECT_LE(f.latency_ms_p999, 0.2 * 1.0101);
    // ... and one more slow frame moves it to the slow frames' bin.
    s.frame(7.0);
    EXPECT_GE(s.timing.latencyQuantile_ms(0.999), 7.0 * 0.99);
    EXPECT_LE(s.timing.latencyQuantile_ms(0.999), 7.0);
}

TEST(SessionTiming, QuantilesOfAUniformSpreadAreWithinOnePercent) {
    SessionTiming timing;
    for (int i = 1; i <= 10'000; ++i)
        timing.add(static_cast<std::uint64_t>(i), i * 0.005, SteadyTime{} + milliseconds(5 * i),
                   i * 0.001);  // 0.001 .. 10 ms
    EXPECT_NEAR(timing.latencyQuantile_ms(0.5), 5.0, 5.0 * 0.011);
    EXPECT_NEAR(timing.latencyQuantile_ms(0.99), 9.9, 9.9 * 0.011);
    EXPECT_NEAR(timing.latencyQuantile_ms(0.999), 9.99, 9.99 * 0.011);
    EXPECT_DOUBLE_EQ(timing.latencyQuantile_ms(1.0), 10.0);
}

TEST(SessionTiming, LargestGapIsInWallTimeAndInFrameIntervals) {
    FakeSession s;
    for (int i = 0; i < 50; ++i)
        s.frame(0.1);
    s.frame(0.1, microseconds(12'500));  // one frame commanded 12.5 ms after the previous one
    for (int i = 0; i < 50; ++i)
        s.frame(0.1);
    SessionTimingFigures f = s.timing.figures();
    EXPECT_NEAR(f.largest_gap_ms, 12.5, 1e-9);
    EXPECT_NEAR(f.largest_gap_intervals, 2.5, 1e-9);
    EXPECT_NEAR(f.largest_gap_frame_time_s, 51 * 0.005, 1e-12);  // the 51st frame ended it
    EXPECT_EQ(f.largest_gap_ended_at, SteadyTime{} + milliseconds(250) + microseconds(12'500));

    // A dropped frame (the sequence skips one) shows as a gap of two intervals.
    FakeSession d;
    for (int i = 0; i < 50; ++i)
        d.frame(0.1);
    d.frame(0.1, milliseconds(10), 2);
    f = d.timing.figures();
    EXPECT_NEAR(f.largest_gap_intervals, 2.0, 1e-9);
}

TEST(SessionTiming, CountsEveryGapLongerThanOneAndAHalfIntervals) {
    FakeSession s;
    for (int i = 0; i < 50; ++i)
        s.frame(0.1);
    s.frame(0.1, microseconds(7'400));  // 1.48 intervals: jitter, not late
    s.frame(0.1, microseconds(2'600));  // the next one catches up
    s.frame(0.1, microseconds(7'600));  // 1.52 intervals: late
    s.frame(0.1, milliseconds(10), 2);  // a dropped frame: late
    for (int i = 0; i < 20; ++i)
        s.frame(0.1);
    s.frame(0.1, milliseconds(40));  // a stall of 8 intervals: late, and the largest
    const SessionTimingFigures f = s.timing.figures();
    EXPECT_EQ(f.late_gaps, 3u);
    EXPECT_NEAR(f.largest_gap_ms, 40.0, 1e-9);
    s.timing.reset();
    EXPECT_EQ(s.timing.figures().late_gaps, 0u);
}

TEST(SessionTiming, EmptyAndResetReportZeros) {
    SessionTiming timing;
    EXPECT_EQ(timing.figures().frames, 0u);
    EXPECT_EQ(timing.latencyQuantile_ms(0.999), 0.0);
    timing.add(1, 0.0, SteadyTime{}, 3.0);
    timing.add(2, 0.005, SteadyTime{} + milliseconds(5), 3.0);
    timing.add(3, 0.010, SteadyTime{} + milliseconds(50), 3.0);
    EXPECT_GT(timing.figures().largest_gap_ms, 0.0);
    timing.reset();
    EXPECT_EQ(timing.figures().frames, 0u);
    EXPECT_EQ(timing.figures().largest_gap_ms, 0.0);
}

}  // namespace
}  // namespace microsteer::pipeline
