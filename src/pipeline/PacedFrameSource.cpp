#include "PacedFrameSource.h"

#include <algorithm>
#include <string_view>
#include <thread>
#include <utility>

namespace microsteer::pipeline {

namespace {

class SteadyPlaybackClock final : public PlaybackClock {
  public:
    SteadyTime now() override { return SteadyClock::now(); }
    void sleepUntil(SteadyTime when) override { std::this_thread::sleep_until(when); }
};

bool isRecordedMaterial(std::string_view spec) {
    return spec.starts_with("file:") || spec.starts_with("images:") || spec.starts_with("replay:");
}

}  // namespace

std::shared_ptr<PlaybackClock> steadyPlaybackClock() {
    return std::make_shared<SteadyPlaybackClock>();
}

PacedFrameSource::PacedFrameSource(std::unique_ptr<camera::FrameSource> source,
                                   std::shared_ptr<PlaybackClock> clock)
    : source_(std::move(source)), clock_(std::move(clock)) {}

Result<camera::FramePtr> PacedFrameSource::grab(std::chrono::milliseconds timeout) {
    const SteadyTime deadline = clock_->now() + timeout;
    if (!held_) {
        Result<camera::FramePtr> next = source_->grab(timeout);
        if (!next)
            return next;
        held_ = std::move(next.value());
    }
    if (!start_) {
        start_ = clock_->now();
        first_source_time_s_ = held_->source_time_s;
    }
    const double offset_s = std::max(0.0, held_->source_time_s - first_source_time_s_);
    const SteadyTime due =
        *start_ + std::chrono::duration_cast<SteadyClock::duration>(Seconds(offset_s));
    if (due > deadline) {
        clock_->sleepUntil(deadline);
        return makeError(ErrorCategory::Timeout, describe() + ": next frame not due yet");
    }
    clock_->sleepUntil(due);
    return std::exchange(held_, nullptr);
}

std::string PacedFrameSource::describe() const {
    return source_->describe() + ", played at its frame rate";
}

std::unique_ptr<camera::FrameSource> pacedIfPlayedAtFrameRate(
    const PipelineSettings& settings, std::unique_ptr<camera::FrameSource> source,
    std::shared_ptr<PlaybackClock> clock) {
    if (!settings.source.play_at_frame_rate || !isRecordedMaterial(settings.source.spec))
        return source;
    return std::make_unique<PacedFrameSource>(std::move(source), std::move(clock));
}

}  // namespace microsteer::pipeline
