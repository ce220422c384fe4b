#include "microsteer/pipeline/SessionTiming.h"

#include <algorithm>
#include <cmath>

namespace microsteer::pipeline {

namespace {

// How fast the frame interval's running mean follows a camera that changes its rate: about
// the last 30 frames. The gap is measured against the interval before it, so one late frame
// does not stretch its own unit.
constexpr double kIntervalSmoothing = 1.0 / 30.0;

}  // namespace

std::size_t SessionTiming::binOf(double latency_ms) {
    if (!(latency_ms > kSmallest_ms))
        return 0;
    const double bin = std::ceil(std::log10(latency_ms / kSmallest_ms) * kBinsPerDecade);
    return std::min(static_cast<std::size_t>(bin), kBins - 1);
}

double SessionTiming::upperEdge_ms(std::size_t bin) {
    return kSmallest_ms * std::pow(10.0, static_cast<double>(bin) / kBinsPerDecade);
}

void SessionTiming::add(std::uint64_t sequence, double source_time_s, SteadyTime commanded_at,
                        double latency_ms) {
    ++counts_[binOf(latency_ms)];
    ++frames_;
    max_latency_ms_ = std::max(max_latency_ms_, latency_ms);
    if (previous_ && sequence > previous_->sequence) {
        const double steps = static_cast<double>(sequence - previous_->sequence);
        const double interval_s = (source_time_s - previous_->source_time_s) / steps;
        const double gap_s = toSeconds(commanded_at - previous_->commanded_at);
        if (frame_interval_s_ > 0.0 && gap_s > kLateGapIntervals * frame_interval_s_)
            ++late_gaps_;
        if (frame_interval_s_ > 0.0 && gap_s > largest_gap_s_) {
            largest_gap_s_ = gap_s;
            largest_gap_interval_s_ = frame_interval_s_;
            largest_gap_frame_time_s_ = source_time_s;
            largest_gap_ended_at_ = commanded_at;
        }
        if (interval_s > 0.0)
            frame_interval_s_ =
                frame_interval_s_ > 0.0
                    ? frame_interval_s_ + kIntervalSmoothing * (interval_s - frame_interval_s_)
                    : interval_s;
    }
    previous_ = Previous{sequence, source_time_s, commanded_at};
}

double SessionTiming::latencyQuantile_ms(double q) const {
    if (frames_ == 0)
        return 0.0;
    // Walk down from the top: the tail quantiles this is for are a few bins below the maximum.
    const auto above = static_cast<std::uint64_t>(
        std::floor((1.0 - std::clamp(q, 0.0, 1.0)) * static_cast<double>(frames_)));
    std::uint64_t seen = 0;
    for (std::size_t bin = binOf(max_latency_ms_) + 1; bin-- > 0;) {
        seen += counts_[bin];
        if (seen > above)
            return std::min(upperEdge_ms(bin), max_latency_ms_);
    }
    return 0.0;
}

SessionTimingFigures SessionTiming::figures() const {
    SessionTimingFigures f;
    f.frames = frames_;
    f.latency_ms_p999 = latencyQuantile_ms(0.999);
    f.latency_ms_max = max_latency_ms_;
    f.largest_gap_ms = largest_gap_s_ * 1e3;
    f.largest_gap_intervals =
        largest_gap_interval_s_ > 0.0 ? largest_gap_s_ / largest_gap_interval_s_ : 0.0;
    f.largest_gap_frame_time_s = largest_gap_frame_time_s_;
    f.largest_gap_ended_at = largest_gap_ended_at_;
    f.late_gaps = late_gaps_;
    return f;
}

}  // namespace microsteer::pipeline
