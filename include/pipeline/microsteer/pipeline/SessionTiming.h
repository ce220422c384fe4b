#pragma once
// The whole session's loop timing, for the figures a ten-minute run is judged by: the tail of
// the latency (p99.9, max) over every frame, not the recent window's, and the largest gap
// between two processed frames in wall time, in milliseconds and in frame intervals.
//
// The latency goes into a fixed histogram of log-spaced bins (1 µs to 100 s, 1 % wide), so
// memory and cost per frame are constant however long the session runs, and a quantile is
// exact to the bin's 1 %. The loop thread adds; another thread may read only a copy taken
// on the loop thread (LoopCore::snapshotInto does that), so there is no locking here.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "microsteer/core/Clock.h"

namespace microsteer::pipeline {

struct SessionTimingFigures {
    std::uint64_t frames{0};
    double latency_ms_p999{0.0};  // 99.9th percentile over the whole session
    double latency_ms_max{0.0};
    // The largest wall-clock time between two consecutive processed frames' coil commands.
    double largest_gap_ms{0.0};
    // That gap over the camera's frame interval (from the frames' own timestamps): 1.0 is a
    // frame on time, 2.0 a frame missed or held up for a whole interval.
    double largest_gap_intervals{0.0};
    // The timestamp (the source's seconds) of the frame that ended it, and when its command
    // went out (the steady clock: CLOCK_MONOTONIC on Linux, to set beside a system trace).
    double largest_gap_frame_time_s{0.0};
    SteadyTime largest_gap_ended_at{};
    // How many gaps were longer than SessionTiming::kLateGapIntervals frame intervals: the
    // ten-minute target (issue 16) is none, and the largest gap alone hides whether a run had
    // one stall or a hundred.
    std::uint64_t late_gaps{0};
};

class SessionTiming {
  public:
    static constexpr double kSmallest_ms = 1e-3;
    static constexpr double kBinsPerDecade = 232.0;  // 10^(1/232) = 1.0100: 1 % wide bins
    static constexpr std::size_t kBins = 1856;       // 8 decades: 1 µs .. 100 s
    // A gap longer than this many frame intervals counts as late: a frame on time is 1.0, one
    // missed frame 2.0, so 1.5 separates jitter from a frame the loop could not keep up with.
    static constexpr double kLateGapIntervals = 1.5;

    // One processed frame: its sequence number and timestamp (the source's seconds), when its
    // coil command was handed over, and its latency (frame available -> command).
    void add(std::uint64_t sequence, double source_time_s, SteadyTime commanded_at,
             double latency_ms);
    void reset() { *this = SessionTiming{}; }

    SessionTimingFigures figures() const;
    // q in [0, 1], to the bin's 1 % (the bin's upper edge, never below the true value; the
    // session's maximum for the last bin in use); 0 when empty.
    double latencyQuantile_ms(double q) const;

  private:
    static std::size_t binOf(double latency_ms);
    static double upperEdge_ms(std::size_t bin);

    std::array<std::uint32_t, kBins> counts_{};
    std::uint64_t frames_{0};
    double max_latency_ms_{0.0};

    struct Previous {
        std::uint64_t sequence;
        double source_time_s;
        SteadyTime commanded_at;
    };
    std::optional<Previous> previous_;
    // A running mean of the source's interval per frame (sequence step), for the gap's unit.
    double frame_interval_s_{0.0};
    double largest_gap_s_{0.0};
    double largest_gap_interval_s_{0.0};  // the frame interval when that gap happened
    double largest_gap_frame_time_s_{0.0};
    SteadyTime largest_gap_ended_at_{};
    std::uint64_t late_gaps_{0};
};

}  // namespace microsteer::pipeline
