#pragma once
// Plays recorded material (a video file, an image sequence, the replay of a recording) at the
// rate it was filmed: each frame is handed over when as much time has passed since the first
// one as source time has. On screen a replay then looks like the experiment did, and the
// loop's threads sleep between frames like they do with a camera. The one place that paces a
// recording: the sources themselves deliver as fast as they are read.

#include <memory>
#include <optional>

#include "microsteer/camera/FrameSource.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

// What pacing waits on: the steady clock, or a test's own.
class PlaybackClock {
  public:
    virtual ~PlaybackClock() = default;
    virtual SteadyTime now() = 0;
    virtual void sleepUntil(SteadyTime when) = 0;
};
std::shared_ptr<PlaybackClock> steadyPlaybackClock();

class PacedFrameSource final : public camera::FrameSource {
  public:
    explicit PacedFrameSource(std::unique_ptr<camera::FrameSource> source,
                              std::shared_ptr<PlaybackClock> clock = steadyPlaybackClock());

    // Holds a frame that is not due within the timeout and returns Timeout; the next call
    // hands it over when it is due. Frames are never dropped or reordered.
    Result<camera::FramePtr> grab(std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    std::optional<double> nominalFps() const override { return source_->nominalFps(); }
    std::uint64_t droppedFrames() const override { return source_->droppedFrames(); }
    bool isSimulation() const override { return source_->isSimulation(); }

  private:
    std::unique_ptr<camera::FrameSource> source_;
    std::shared_ptr<PlaybackClock> clock_;
    camera::FramePtr held_;            // read from the source, not yet due
    std::optional<SteadyTime> start_;  // when the first frame was handed over
    double first_source_time_s_{0.0};
};

// `source` paced (PacedFrameSource) when the settings ask for recorded material to be played
// at its frame rate (source.play_at_frame_rate: the app, `run --realtime`) and the source is
// recorded material (file:, images:, replay:); otherwise `source` itself. A live camera sets
// its own pace, the simulated microscope has simulation.realtime, which never paces anything
// else.
std::unique_ptr<camera::FrameSource> pacedIfPlayedAtFrameRate(
    const PipelineSettings& settings, std::unique_ptr<camera::FrameSource> source,
    std::shared_ptr<PlaybackClock> clock = steadyPlaybackClock());

}  // namespace microsteer::pipeline
