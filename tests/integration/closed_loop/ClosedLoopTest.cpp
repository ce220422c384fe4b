// Whole loops on the simulated world: the robot goes where it is sent; the threaded loop
// starts, steers and stops with the coils at zero, also when its source hangs.

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/LockstepRunner.h"
#include "microsteer/sim/World.h"

namespace microsteer::pipeline {
namespace {

PipelineSettings quietWorld(std::uint64_t seed) {
    PipelineSettings s;
    s.simulation.seed = seed;
    s.simulation.distractor_count = 2;
    return s;
}

// Runs the threaded loop until it has processed three frames (bounded), stops it, and returns
// the last snapshot (nullptr if none came).
std::shared_ptr<const LoopSnapshot> snapshotAfterThreeFrames(Devices devices,
                                                             const PipelineSettings& settings) {
    ClosedLoop loop(std::move(devices), settings);
    loop.start();
    const SteadyTime give_up = SteadyClock::now() + std::chrono::seconds(10);
    std::shared_ptr<const LoopSnapshot> s;
    while (SteadyClock::now() < give_up && !(s && s->statistics.frames_processed >= 3)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        s = loop.latestSnapshot();
    }
    loop.stop();
    return s;
}

TEST(ClosedLoopOnTheSimulatedWorld, TheSelectedRobotReachesAClickedTarget) {
    const PipelineSettings settings = quietWorld(11);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    const ImageToLab image_to_lab = devices->image_to_lab;
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    const LabVec_um start = runner.lastFrame()->ground_truth->particles.front().position_um;
    const LabVec_um target = start + LabVec_um{-45.0, 40.0};  // 60 um away
    runner.post(SelectRobotAt{image_to_lab.toPixels(start), 20.0});
    runner.post(SetTarget{target});
    runner.post(Arm{});
    // 60 um at 8 um/s is 7.5 s in a straight line; allow three times that.
    const int max_frames = static_cast<int>(3.0 * 7.5 * settings.simulation.fps);
    double closest_um = 1e9;
    for (int i = 0; i < max_frames && closest_um > 5.0; ++i) {
        ASSERT_TRUE(runner.step().ok());
        const LabVec_um robot = runner.lastFrame()->ground_truth->particles.front().position_um;
        closest_um = std::min(closest_um, (robot - target).norm());
    }
    EXPECT_LE(closest_um, 5.0) << "the robot never came within 5 um of the target";
    EXPECT_TRUE(runner.telemetry().field_on);
    EXPECT_EQ(runner.telemetry().track_state, RobotTrackState::Tracking);
}

TEST(ClosedLoopOnTheSimulatedWorld, WithoutArmingTheFieldStaysOffAndTheRobotDrifts) {
    const PipelineSettings settings = quietWorld(12);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    std::shared_ptr<sim::World> world = devices->world;
    const ImageToLab image_to_lab = devices->image_to_lab;
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    const LabVec_um start = runner.lastFrame()->ground_truth->particles.front().position_um;
    runner.post(SelectRobotAt{image_to_lab.toPixels(start), 20.0});
    runner.post(SetTarget{start + LabVec_um{50.0, 0.0}});
    for (int i = 0; i < 60; ++i)
        ASSERT_TRUE(runner.step().ok());
    EXPECT_FALSE(runner.telemetry().field_on);
    EXPECT_EQ(runner.telemetry().field_off_reason, FieldOffReason::NotArmed);
    const FieldVector_mT b = world->field_mT();
    EXPECT_EQ(b.x, 0.0);
    EXPECT_EQ(b.y, 0.0);
}

TEST(ClosedLoopOnTheSimulatedWorld, TheThreadedLoopSteersInRealTimeAndStopsAtZero) {
    PipelineSettings settings = quietWorld(13);
    settings.simulation.realtime = true;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    std::shared_ptr<sim::World> world = devices->world;
    const ImageToLab image_to_lab = devices->image_to_lab;
    const LabVec_um start = settings.simulation.imageToLab().toLab(PixelVec{
        (settings.simulation.width_px - 1) / 2.0, (settings.simulation.height_px - 1) / 2.0});
    ClosedLoop loop(std::move(devices.value()), settings);
    std::atomic<int> observed{0};
    loop.setFrameObserver([&](const std::shared_ptr<const LoopSnapshot>&) { ++observed; });
    ASSERT_TRUE(loop.post(SelectRobotAt{image_to_lab.toPixels(start), 30.0}).ok());
    ASSERT_TRUE(loop.post(SetTarget{start + LabVec_um{60.0, 0.0}}).ok());
    ASSERT_TRUE(loop.post(Arm{}).ok());
    loop.start();
    // Wait (bounded) until the loop has steered for a while.
    const SteadyTime give_up = SteadyClock::now() + std::chrono::seconds(20);
    std::shared_ptr<const LoopSnapshot> s;
    while (SteadyClock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        s = loop.latestSnapshot();
        if (s && s->statistics.frames_processed >= 30 && s->telemetry.field_on)
            break;
    }
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->telemetry.field_on) << toString(s->telemetry.field_off_reason);
    EXPECT_TRUE(s->simulation);
    EXPECT_GT(observed.load(), 0);
    // The real-time simulator sets the pace, so real-time priority is asked for; granted or
    // refused, the snapshot says which.
    EXPECT_TRUE(s->scheduling.starts_with("loop thread: real-time priority (SCHED_FIFO 20)") ||
                s->scheduling.find("refused") != std::string::npos)
        << s->scheduling;
    loop.stop();
    EXPECT_FALSE(loop.running());
    // After stop the world sees zero current: let its lag settle and look at the field.
    world->advance(0.2);
    const FieldVector_mT b = world->field_mT();
    EXPECT_NEAR(b.x, 0.0, 1e-9);
    EXPECT_NEAR(b.y, 0.0, 1e-9);
}

TEST(ClosedLoopOnTheSimulatedWorld, WithRealtimePriorityOffTheThreadsKeepNormalScheduling) {
    PipelineSettings settings = quietWorld(15);
    settings.simulation.realtime = true;
    settings.simulation.fps = 100.0;
    settings.loop.realtime_priority = false;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    const std::shared_ptr<const LoopSnapshot> s =
        snapshotAfterThreeFrames(std::move(devices.value()), settings);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->scheduling,
              "loop thread: normal priority (real-time priority off in the settings)");
}

TEST(ClosedLoopOnTheSimulatedWorld, AFreeRunningSourceKeepsNormalPriority) {
    // Frames as fast as they can be rendered: real-time threads would hold both cores.
    PipelineSettings settings = quietWorld(16);
    settings.simulation.realtime = false;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    EXPECT_FALSE(devices->source_sets_the_pace);
    const std::shared_ptr<const LoopSnapshot> s =
        snapshotAfterThreeFrames(std::move(devices.value()), settings);
    ASSERT_TRUE(s);
    EXPECT_NE(s->scheduling.find("normal priority (the source delivers as fast as it is read"),
              std::string::npos)
        << s->scheduling;
}

TEST(ClosedLoopOnTheSimulatedWorld, EmergencyStopFromAnotherThreadZeroesTheField) {
    PipelineSettings settings = quietWorld(14);
    settings.simulation.realtime = true;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    std::shared_ptr<sim::World> world = devices->world;
    const ImageToLab image_to_lab = devices->image_to_lab;
    const LabVec_um start = settings.simulation.imageToLab().toLab(PixelVec{
        (settings.simulation.width_px - 1) / 2.0, (settings.simulation.height_px - 1) / 2.0});
    ClosedLoop loop(std::move(devices.value()), settings);
    ASSERT_TRUE(loop.post(SelectRobotAt{image_to_lab.toPixels(start), 30.0}).ok());
    ASSERT_TRUE(loop.post(SetTarget{start + LabVec_um{60.0, 0.0}}).ok());
    ASSERT_TRUE(loop.post(Arm{}).ok());
    loop.start();
    const SteadyTime give_up = SteadyClock::now() + std::chrono::seconds(20);
    while (SteadyClock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        auto s = loop.latestSnapshot();
        if (s && s->telemetry.field_on)
            break;
    }
    std::thread([&] { loop.emergencyStop(); }).join();
    // Within a few frames every snapshot says the field is off because of the stop.
    std::shared_ptr<const LoopSnapshot> s;
    const SteadyTime until = SteadyClock::now() + std::chrono::seconds(5);
    while (SteadyClock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        s = loop.latestSnapshot();
        if (s && s->telemetry.field_off_reason == FieldOffReason::EmergencyStop)
            break;
    }
    ASSERT_TRUE(s);
    EXPECT_FALSE(s->telemetry.field_on);
    EXPECT_EQ(s->telemetry.field_off_reason, FieldOffReason::EmergencyStop);
    EXPECT_FALSE(s->telemetry.armed);
    loop.stop();
}

// A source whose grab() never returns after its first frame, whatever its timeout (a driver
// hung in a read), until the test opens the gate; it says when it is destroyed.
struct Gate {
    std::mutex mutex;
    std::condition_variable cv;
    bool open{false};
    bool source_destroyed{false};
};

class HangingSource final : public camera::FrameSource {
  public:
    explicit HangingSource(std::shared_ptr<Gate> gate) : gate_(std::move(gate)) {}
    ~HangingSource() override {
        const std::lock_guard lock(gate_->mutex);
        gate_->source_destroyed = true;
        gate_->cv.notify_all();
    }
    Result<camera::FramePtr> grab(std::chrono::milliseconds) override {
        if (!delivered_) {
            delivered_ = true;
            auto frame = std::make_shared<camera::Frame>();
            frame->image = cv::Mat(48, 64, CV_8UC1, cv::Scalar(128));
            return camera::FramePtr(std::move(frame));
        }
        std::unique_lock lock(gate_->mutex);
        gate_->cv.wait(lock, [&] { return gate_->open; });
        return makeError(ErrorCategory::EndOfStream, "gate opened");
    }
    std::string describe() const override { return "hanging source"; }
    std::optional<double> nominalFps() const override { return 30.0; }

  private:
    std::shared_ptr<Gate> gate_;
    bool delivered_{false};
};

// Stands for a real amplifier: the frame watchdog is on.
class CountingCoils final : public coils::CoilDriver {
  public:
    void requestArm() override {}
    coils::ArmProgress armProgress() const override { return coils::ArmProgress::armed(); }
    Result<void> apply(const CoilCurrents_A&) override { return {}; }
    void safeStop() noexcept override { ++safe_stops; }
    coils::CoilStatus status() const override {
        coils::CoilStatus s;
        s.connected = true;
        return s;
    }
    std::string describe() const override { return "counting coils"; }
    std::atomic<int> safe_stops{0};
};

TEST(ClosedLoopWithAHangingSource, TheWatchdogStopsTheCoilsAndStopReturnsAnyway) {
    auto gate = std::make_shared<Gate>();
    Devices devices;
    devices.camera = std::make_unique<HangingSource>(gate);
    auto coils = std::make_unique<CountingCoils>();
    CountingCoils* counting = coils.get();
    devices.coils = std::move(coils);
    devices.image_to_lab = ImageToLab(0.345, 48);
    PipelineSettings settings;
    settings.loop.realtime_priority = false;
    {
        ClosedLoop loop(std::move(devices), settings);
        loop.start();
        // The first frame, then nothing: the watchdog fires after 200 ms (30 fps).
        std::shared_ptr<const LoopSnapshot> s;
        const SteadyTime give_up = SteadyClock::now() + std::chrono::seconds(10);
        while (SteadyClock::now() < give_up && !(s && s->fault)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            s = loop.latestSnapshot();
        }
        ASSERT_TRUE(s && s->fault) << "no stall reported";
        EXPECT_EQ(s->fault->reason, FieldOffReason::CameraStalled);
        EXPECT_EQ(s->telemetry.field_off_reason, FieldOffReason::CameraStalled);
        EXPECT_GT(counting->safe_stops.load(), 0);
        const SteadyTime before_stop = SteadyClock::now();
        loop.stop();  // the capture thread is stuck in grab(): stop must not wait for it
        const double stop_s = toSeconds(SteadyClock::now() - before_stop);
        std::printf("[ figure ] stop() returned after %.0f ms\n", stop_s * 1e3);
        EXPECT_LT(stop_s, 5.0);
        EXPECT_EQ(loop.latestSnapshot()->telemetry.field_off_reason, FieldOffReason::CameraStalled);
    }
    // The thread left behind still owns the source; opening the gate lets it finish.
    std::unique_lock lock(gate->mutex);
    gate->open = true;
    gate->cv.notify_all();
    EXPECT_TRUE(
        gate->cv.wait_for(lock, std::chrono::seconds(10), [&] { return gate->source_destroyed; }));
}

// A camera with its own acquisition thread: once the loop has attached its slot, frames are
// published straight into it (here by the test's thread, which stands for the camera's). It
// counts grab() calls: a capture thread would make them.
class PushingSource final : public camera::FrameSource {
  public:
    bool attach(const std::shared_ptr<camera::LatestFrameSlot>& slot) override {
        slot_ = slot;
        return true;
    }
    Result<camera::FramePtr> grab(std::chrono::milliseconds timeout) override {
        ++grabs;
        std::this_thread::sleep_for(timeout);
        return makeError(ErrorCategory::Timeout, "pushing source: frames are pushed");
    }
    std::string describe() const override { return "pushing source"; }
    std::optional<double> nominalFps() const override { return 30.0; }

    camera::FramePtr push(std::uint64_t sequence) {
        auto frame = std::make_shared<camera::Frame>();
        frame->image = cv::Mat(48, 64, CV_8UC1, cv::Scalar(128));
        frame->sequence = sequence;
        frame->source_time_s = static_cast<double>(sequence) / 30.0;
        camera::FramePtr published = std::move(frame);
        slot_->publish(published, SteadyClock::now());
        return published;
    }
    const std::shared_ptr<camera::LatestFrameSlot>& slot() const { return slot_; }
    std::atomic<int> grabs{0};

  private:
    std::shared_ptr<camera::LatestFrameSlot> slot_;
};

// Pulled, never ending: a capture thread grabs it.
class PulledSource final : public camera::FrameSource {
  public:
    Result<camera::FramePtr> grab(std::chrono::milliseconds) override {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return makeError(ErrorCategory::Timeout, "pulled source: nothing yet");
    }
    std::string describe() const override { return "pulled source"; }
    std::optional<double> nominalFps() const override { return 30.0; }
};

int threadsOfThisProcess() {
    int n = 0;
    for ([[maybe_unused]] const auto& task : std::filesystem::directory_iterator("/proc/self/task"))
        ++n;
    return n;
}

Devices devicesWith(std::unique_ptr<camera::FrameSource> source) {
    Devices devices;
    devices.camera = std::move(source);
    devices.coils = std::make_unique<CountingCoils>();
    devices.coils_simulated = true;  // no frame watchdog: the test sets the pace
    devices.image_to_lab = ImageToLab(0.345, 48);
    return devices;
}

// Threads that start() adds for a source.
int threadsStartedFor(std::unique_ptr<camera::FrameSource> source) {
    PipelineSettings settings;
    settings.loop.realtime_priority = false;
    ClosedLoop loop(devicesWith(std::move(source)), settings);
    const int before = threadsOfThisProcess();
    loop.start();
    const int after = threadsOfThisProcess();
    loop.stop();
    return after - before;
}

// Issue 14.3: a push source's frame reaches the loop through one slot and no thread between.
TEST(ClosedLoopWithAPushSource, EachFrameReachesTheLoopThroughTheOneSlotItWasPublishedInto) {
    auto source = std::make_unique<PushingSource>();
    PushingSource* pushing = source.get();
    PipelineSettings settings;
    settings.loop.realtime_priority = false;
    ClosedLoop loop(devicesWith(std::move(source)), settings);
    loop.start();
    ASSERT_TRUE(pushing->slot()) << "the loop did not attach its slot";
    constexpr int kFrames = 10;
    for (int k = 1; k <= kFrames; ++k) {
        const camera::FramePtr published = pushing->push(static_cast<std::uint64_t>(k));
        std::shared_ptr<const LoopSnapshot> s;
        const SteadyTime give_up = SteadyClock::now() + std::chrono::seconds(10);
        while (SteadyClock::now() < give_up &&
               !(s && s->statistics.frames_processed >= static_cast<std::uint64_t>(k))) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            s = loop.latestSnapshot();
        }
        ASSERT_TRUE(s && s->statistics.frames_processed == static_cast<std::uint64_t>(k))
            << "frame " << k << " was not processed";
        EXPECT_EQ(s->frame.get(), published.get()) << "frame " << k << " is not the one pushed";
    }
    loop.stop();
    // One hand-over a frame, into the slot the loop reads; nobody grabbed the source.
    EXPECT_EQ(pushing->slot()->published(), static_cast<std::uint64_t>(kFrames));
    EXPECT_EQ(pushing->slot()->dropped(), 0u);
    EXPECT_EQ(pushing->grabs.load(), 0);
}

TEST(ClosedLoopWithAPushSource, NoCaptureThreadStandsBetweenTheCameraAndTheLoop) {
    const int for_pulled = threadsStartedFor(std::make_unique<PulledSource>());
    const int for_pushed = threadsStartedFor(std::make_unique<PushingSource>());
    EXPECT_EQ(for_pulled, 2) << "a loop thread and a capture thread";
    EXPECT_EQ(for_pushed, 1) << "the loop thread only";
}

// Commands reach the loop through a bounded queue (issue 14.5): nobody drains a loop that has
// not started, so the 65th command is refused at once, with the reason, instead of blocking.
TEST(ClosedLoopCommands, AFullQueueRefusesTheCommandAtOnce) {
    const PipelineSettings settings = quietWorld(4);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    ClosedLoop loop(std::move(devices.value()), settings);
    for (int i = 0; i < 64; ++i)
        ASSERT_TRUE(loop.post(ClearGoal{}).ok()) << "command " << i + 1;
    const Result<void> refused = loop.post(Arm{});
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("the loop's command queue is full"), std::string::npos)
        << refused.error().message;
}

}  // namespace
}  // namespace microsteer::pipeline
