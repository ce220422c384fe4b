// A recording played at its frame rate: frames come in order, none dropped, each when as much
// time has passed since the first as source time has; a frame not due within the timeout is
// held, not lost. A replay is paced once, by this, and only when source.play_at_frame_rate
// says so (never by simulation.realtime). Time is a fake clock's: nothing here measures the
// machine's speed.

#include "PacedFrameSource.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>

#include "microsteer/pipeline/Devices.h"
#include "microsteer/record/Recorder.h"
#include "microsteer/record/ReplaySource.h"
#include "unit/record/RecordTestSupport.h"

namespace microsteer::pipeline {
namespace {

using std::chrono::milliseconds;

// Time moves only when something sleeps on it; it counts the waits.
class FakePlaybackClock final : public PlaybackClock {
  public:
    SteadyTime now() override { return now_; }
    void sleepUntil(SteadyTime when) override {
        ++waits;
        now_ = std::max(now_, when);
    }
    double secondsSince(SteadyTime t) const { return toSeconds(now_ - t); }
    int waits{0};

  private:
    SteadyTime now_{SteadyTime{} + std::chrono::hours(1)};
};

// Hands over frames with the given source times at once (as a file is read).
class InstantSource final : public camera::FrameSource {
  public:
    explicit InstantSource(std::deque<double> times_s) : times_s_(std::move(times_s)) {}
    Result<camera::FramePtr> grab(milliseconds) override {
        if (times_s_.empty())
            return makeError(ErrorCategory::EndOfStream, "end of the test recording");
        auto f = std::make_shared<camera::Frame>();
        f->sequence = sequence_++;
        f->source_time_s = times_s_.front();
        times_s_.pop_front();
        return camera::FramePtr(std::move(f));
    }
    std::string describe() const override { return "test recording"; }
    std::optional<double> nominalFps() const override { return 20.0; }

  private:
    std::deque<double> times_s_;
    std::uint64_t sequence_{0};
};

TEST(PacedFrameSource, HandsFramesOverAtTheirSourceTimeInOrder) {
    auto clock = std::make_shared<FakePlaybackClock>();
    PacedFrameSource paced(std::make_unique<InstantSource>(std::deque<double>{5.0, 5.05, 5.10}),
                           clock);
    const SteadyTime start = clock->now();
    for (std::uint64_t n = 0; n < 3; ++n) {
        Result<camera::FramePtr> f = paced.grab(milliseconds(1000));
        ASSERT_TRUE(f.ok()) << f.error().message;
        EXPECT_EQ(f.value()->sequence, n);
        EXPECT_NEAR(clock->secondsSince(start), 0.05 * static_cast<double>(n), 1e-6);
    }
    const Result<camera::FramePtr> end = paced.grab(milliseconds(10));
    ASSERT_FALSE(end.ok());
    EXPECT_EQ(end.error().category, ErrorCategory::EndOfStream);
}

TEST(PacedFrameSource, AFrameNotDueWithinTheTimeoutIsHeldNotLost) {
    auto clock = std::make_shared<FakePlaybackClock>();
    PacedFrameSource paced(std::make_unique<InstantSource>(std::deque<double>{0.0, 0.5}), clock);
    const SteadyTime start = clock->now();
    ASSERT_TRUE(paced.grab(milliseconds(1000)).ok());
    const Result<camera::FramePtr> early = paced.grab(milliseconds(10));
    ASSERT_FALSE(early.ok());
    EXPECT_EQ(early.error().category, ErrorCategory::Timeout);
    EXPECT_NEAR(clock->secondsSince(start), 0.010, 1e-6) << "waited its whole timeout";
    Result<camera::FramePtr> later = paced.grab(milliseconds(2000));
    ASSERT_TRUE(later.ok());
    EXPECT_EQ(later.value()->sequence, 1u);
    EXPECT_NEAR(clock->secondsSince(start), 0.5, 1e-6);
    EXPECT_EQ(paced.describe(), "test recording, played at its frame rate");
}

// A raw recording of `frames` frames filmed at 30 fps.
void recordAt30Fps(const std::filesystem::path& folder, int frames) {
    record::RecordingSettings s;
    s.folder = folder;
    s.session_name = "run";
    s.raw_video = true;
    s.annotated_video = false;
    s.backpressure = record::Backpressure::WaitForRecorder;
    auto rec = record::Recorder::start(s, "{}");
    ASSERT_TRUE(rec) << rec.error().message;
    for (int i = 0; i < frames; ++i) {
        record::RecordItem item;
        item.frame = record::test::syntheticFrame(i);  // source time i / 30 s
        item.telemetry.frame_sequence = static_cast<std::uint64_t>(i);
        item.telemetry.t_s = item.frame->source_time_s;
        ASSERT_TRUE((*rec)->submit(std::move(item)));
    }
    ASSERT_TRUE((*rec)->stop());
}

PipelineSettings replayOf(const std::filesystem::path& folder) {
    PipelineSettings settings;
    settings.source.spec = "replay:" + (folder / "run").string();
    return settings;
}

TEST(ReplayPacing, AReplayAtItsFrameRateIsPacedOnce) {
    record::test::TempFolder dir("paced-once");
    constexpr int kFrames = 15;
    recordAt30Fps(dir.path(), kFrames);
    PipelineSettings settings = replayOf(dir.path());
    settings.source.play_at_frame_rate = true;
    auto replay = record::openReplaySource(dir.path() / "run");
    ASSERT_TRUE(replay) << replay.error().message;
    auto clock = std::make_shared<FakePlaybackClock>();
    std::unique_ptr<camera::FrameSource> played =
        pacedIfPlayedAtFrameRate(settings, std::move(replay.value()), clock);
    const SteadyTime start = clock->now();
    std::vector<double> handed_over_s;
    for (int got = 0; got < kFrames;) {
        Result<camera::FramePtr> f = played->grab(milliseconds(50));
        if (!f) {
            ASSERT_EQ(f.error().category, ErrorCategory::Timeout) << f.error().message;
            continue;  // not due yet: the same frame comes with a later call
        }
        EXPECT_EQ((*f)->sequence, static_cast<std::uint64_t>(got));
        handed_over_s.push_back(clock->secondsSince(start));
        ++got;
    }
    // 15 frames at 30 fps: the last one 14/30 s after the first, one frame interval apart,
    // not twice that (a second pacer would also add a wait per frame).
    EXPECT_NEAR(handed_over_s.back(), (kFrames - 1) / 30.0, 1e-3);
    for (std::size_t i = 1; i < handed_over_s.size(); ++i)
        EXPECT_NEAR(handed_over_s[i] - handed_over_s[i - 1], 1.0 / 30.0, 1e-3) << "frame " << i;
    EXPECT_EQ(clock->waits, kFrames) << "one wait per frame: paced once";
    const std::string described = played->describe();
    EXPECT_NE(described.find("played at its frame rate"), std::string::npos) << described;
}

TEST(ReplayPacing, TheSimulatorsRealtimeDoesNotPaceAReplay) {
    record::test::TempFolder dir("realtime-not-paced");
    recordAt30Fps(dir.path(), 3);
    PipelineSettings settings = replayOf(dir.path());
    settings.simulation.realtime = true;  // a simulation setting: not the replay's
    settings.source.play_at_frame_rate = false;
    auto replay = record::openReplaySource(dir.path() / "run");
    ASSERT_TRUE(replay) << replay.error().message;
    const camera::FrameSource* opened = replay.value().get();
    auto clock = std::make_shared<FakePlaybackClock>();
    std::unique_ptr<camera::FrameSource> played =
        pacedIfPlayedAtFrameRate(settings, std::move(replay.value()), clock);
    EXPECT_EQ(played.get(), opened) << "wrapped in a pacer";
    for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(played->grab(milliseconds(50)).ok());
    EXPECT_EQ(clock->waits, 0);
}

TEST(ReplayPacing, OpenDevicesPacesAReplayOnlyWhenTheSourceSettingSaysSo) {
    record::test::TempFolder dir("open-devices");
    recordAt30Fps(dir.path(), 3);
    PipelineSettings settings = replayOf(dir.path());
    settings.simulation.realtime = true;
    Result<Devices> unpaced = openDevices(settings);
    ASSERT_TRUE(unpaced) << unpaced.error().message;
    EXPECT_EQ(unpaced->camera->describe().find("played at its frame rate"), std::string::npos)
        << unpaced->camera->describe();
    settings.source.play_at_frame_rate = true;
    Result<Devices> paced = openDevices(settings);
    ASSERT_TRUE(paced) << paced.error().message;
    const std::string described = paced->camera->describe();
    const auto at = described.find("played at its frame rate");
    ASSERT_NE(at, std::string::npos) << described;
    EXPECT_EQ(described.find("played at its frame rate", at + 1), std::string::npos)
        << "paced twice: " << described;
    EXPECT_EQ(described.find("paced"), std::string::npos) << "the replay paces too: " << described;
}

// Live cameras pace themselves; the simulated microscope has its own realtime.
TEST(ReplayPacing, OnlyRecordedMaterialIsPaced) {
    for (const char* spec : {"file:run.avi", "images:frames/*.png", "replay:run"}) {
        PipelineSettings settings;
        settings.source.spec = spec;
        settings.source.play_at_frame_rate = true;
        auto source = std::make_unique<InstantSource>(std::deque<double>{0.0});
        const camera::FrameSource* raw = source.get();
        EXPECT_NE(pacedIfPlayedAtFrameRate(settings, std::move(source)).get(), raw) << spec;
    }
    for (const char* spec : {"sim", "opencv:0", "genicam:fake"}) {
        PipelineSettings settings;
        settings.source.spec = spec;
        settings.source.play_at_frame_rate = true;
        auto source = std::make_unique<InstantSource>(std::deque<double>{0.0});
        const camera::FrameSource* raw = source.get();
        EXPECT_EQ(pacedIfPlayedAtFrameRate(settings, std::move(source)).get(), raw) << spec;
    }
}

}  // namespace
}  // namespace microsteer::pipeline
