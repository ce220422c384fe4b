#include "microsteer/pipeline/ClosedLoop.h"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "CommandInbox.h"
#include "SnapshotPool.h"
#include "microsteer/coils/ActuationModel.h"
#include "microsteer/core/ThreadPriority.h"
#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/LoopCore.h"

namespace microsteer::pipeline {

namespace {
// How long a thread waits before it re-checks whether it should stop; also the loop's
// heartbeat: with no frame for this long it still runs the frame watchdog.
constexpr std::chrono::milliseconds kHeartbeat{50};

// How long stop() waits for the capture thread. A source's grab() should return within its
// timeout, but a driver may not (a device that hangs in a read): stop() then leaves the thread
// to finish on its own rather than hang the program with it.
constexpr std::chrono::milliseconds kCaptureJoinTimeout{1000};

enum class CapturePriority { NotYetKnown, Realtime, Normal };

// The source and the slot the loop thread takes frames from: the one slot a frame passes
// through. A push source publishes into it from its own thread; a pull source is grabbed by the
// capture thread, which publishes. Shared with that thread, so that a capture thread left
// behind by stop() keeps its source and the slot alive until its grab() returns.
struct CaptureShared {
    explicit CaptureShared(std::unique_ptr<camera::FrameSource> source)
        : camera(std::move(source)) {}
    const std::unique_ptr<camera::FrameSource> camera;
    const std::shared_ptr<camera::LatestFrameSlot> slot{
        std::make_shared<camera::LatestFrameSlot>()};
    std::atomic<bool> stopping{false};
    std::atomic<CapturePriority> priority{CapturePriority::NotYetKnown};
    std::mutex finished_mutex;
    std::condition_variable finished_cv;
    bool finished{false};
};
}  // namespace

class ClosedLoop::Impl {
  public:
    Impl(Devices devices, PipelineSettings settings)
        : devices_(std::move(devices))
        , settings_(std::move(settings))
        , core_(*devices_.coils, makeFieldCommanderOrThrow(settings_.coils, *devices_.coils),
                devices_.image_to_lab, settings_, frameWatchdogFor(devices_))
        // Once, here: a GenICam camera's description reads registers, which on a GigE camera
        // are network round trips, far too slow for every frame on the loop thread.
        , source_description_(devices_.camera->describe())
        , coil_description_(devices_.coils->describe())
        , source_is_simulation_(devices_.camera->isSimulation())
        , capture_(std::make_shared<CaptureShared>(std::move(devices_.camera))) {
        core_.setEvents(loopEventsFor(devices_, settings_));
        events_ = core_.events();  // a copy for the caller's thread (e-stop, stop)
    }

    ~Impl() { stop(); }

    void start() {
        // Once: a capture thread that stop() had to leave behind still uses the source.
        if (started_ || running_.exchange(true))
            return;
        started_ = true;
        // A push source publishes into the loop's slot from its own thread: no capture thread.
        source_pushes_ = capture_->camera->attach(capture_->slot);
        if (!source_pushes_) {
            const int priority = realTimePriorityWanted() ? settings_.loop.loop_priority - 1 : 0;
            capture_thread_ =
                std::thread([shared = capture_, priority] { captureLoop(*shared, priority); });
        }
        loop_thread_ = std::thread([this] { steerLoop(); });
    }

    void stop() {
        if (!running_.exchange(false)) {
            devices_.coils->safeStop();
            return;
        }
        events_.loop("stop", EventSeverity::Info, "stop requested");
        stopping_ = true;
        capture_->stopping = true;
        capture_->slot->interrupt();
        // The loop thread never blocks for long: it waits on the slot in heartbeats, and the
        // interrupt wakes it at once.
        if (loop_thread_.joinable())
            loop_thread_.join();
        // The loop thread has ended, so nothing sends currents any more: zero them now, and
        // say so in one last snapshot (observers see the coils as they are now, at zero).
        core_.shutdown();
        ended_ = true;  // the loop thread is gone: this snapshot is the last
        publishSnapshot(nullptr, /*notify_observer=*/false);
        joinOrLeaveCaptureThread();
    }

    Result<void> post(LoopCommand command) { return commands_.post(std::move(command)); }

    void emergencyStop() noexcept {
        // Straight to the driver from this thread: the loop may be busy; the flag makes the
        // loop keep the field off until an explicit Arm.
        devices_.coils->safeStop();
        emergency_requested_ = true;
        events_.coils("e-stop", EventSeverity::Warning,
                      "emergency stop: zero and disarm sent at once from the caller's thread");
    }

    std::shared_ptr<const LoopSnapshot> latestSnapshot() const {
        std::lock_guard lock(snapshot_mutex_);
        return snapshot_;
    }

    void setFrameObserver(std::function<void(const std::shared_ptr<const LoopSnapshot>&)> o) {
        observer_ = std::move(o);
    }

    const PipelineSettings& settings() const { return settings_; }
    bool running() const { return running_; }
    const std::shared_ptr<DeviceEventLog>& events() const { return devices_.events; }

  private:
    // On the capture thread; touches nothing but `shared`, which it co-owns.
    static void captureLoop(CaptureShared& shared, int realtime_priority) {
        // One step below the loop thread: a frame reaches the slot promptly, and the loop
        // thread still preempts the capture thread (the simulator renders on it).
        if (realtime_priority > 0) {
            const ThreadPriorityReport r =
                requestRealtimePriorityForThisThread(realtime_priority, "capture thread");
            shared.priority = r.realtime ? CapturePriority::Realtime : CapturePriority::Normal;
        }
        while (!shared.stopping) {
            Result<camera::FramePtr> grabbed = shared.camera->grab(kHeartbeat);
            if (grabbed.ok()) {
                shared.slot->publish(std::move(grabbed.value()), SteadyClock::now());
                continue;
            }
            const Error& e = grabbed.error();
            if (e.category == ErrorCategory::Timeout || e.category == ErrorCategory::Transient)
                continue;
            shared.slot->publishEnd(e);
            break;
        }
        const std::lock_guard lock(shared.finished_mutex);
        shared.finished = true;
        shared.finished_cv.notify_all();
    }

    void joinOrLeaveCaptureThread() {
        if (!capture_thread_.joinable())
            return;
        std::unique_lock lock(capture_->finished_mutex);
        const bool finished = capture_->finished_cv.wait_for(lock, kCaptureJoinTimeout,
                                                             [&] { return capture_->finished; });
        lock.unlock();
        if (finished) {
            capture_thread_.join();
            return;
        }
        // Stuck in the source's grab(): it owns a share of what it uses, so it can finish
        // (and close the source) whenever the grab returns, or never, without hanging us.
        capture_thread_.detach();
    }

    void steerLoop() {
        if (realTimePriorityWanted())
            scheduling_ =
                requestRealtimePriorityForThisThread(settings_.loop.loop_priority, "loop thread")
                    .text;
        else if (!settings_.loop.realtime_priority)
            scheduling_ = "loop thread: normal priority (real-time priority off in the settings)";
        else
            scheduling_ =
                "loop thread: normal priority (the source delivers as fast as it is read, not at "
                "its own rate)";
        if (source_pushes_)
            scheduling_ += "; frames published by the camera's own thread";
        core_.events().loop("start", EventSeverity::Info, scheduling_);
        try {
            steerUntilStopped();
        } catch (const std::exception& e) {
            endOnFailure(e.what());
        } catch (...) {
            endOnFailure("unknown exception");
        }
    }

    // Anything thrown on the loop thread: zeros on the wire first, then the last snapshot.
    void endOnFailure(const char* what) noexcept {
        core_.loopFailed(what);
        try {
            end_message_ = std::string("loop failed: ") + what;
            ended_ = true;
            publishSnapshot(nullptr);
        } catch (...) {
            // The coils are at zero; observers keep the previous snapshot.
        }
    }

    void steerUntilStopped() {
        core_.restartFrameWatchdog(SteadyClock::now());
        while (!stopping_) {
            camera::LatestFrameSlot::Taken taken = capture_->slot->take(kHeartbeat);
            if (emergency_requested_.exchange(false))
                core_.emergencyStop();
            if (!taken.frame) {
                retryHandOver();
                if (taken.end) {
                    // The source ended or failed: nothing to steer on, so the field goes off.
                    const bool at_end = taken.end->category == ErrorCategory::EndOfStream;
                    core_.events().source(at_end ? "end of stream" : "failed",
                                          at_end ? EventSeverity::Info : EventSeverity::Fault,
                                          taken.end->message);
                    core_.emergencyStop();
                    end_message_ = std::string("source ") + toString(taken.end->category) + ": " +
                                   taken.end->message;
                    ended_ = true;  // nothing follows: observers can tell "ended" from "stalled"
                    publishSnapshot(nullptr);
                    return;
                }
                if (!stopping_ && core_.waitingForFrame(SteadyClock::now()))
                    publishSnapshot(nullptr);  // the stall, at once: no frame will carry it
                continue;
            }
            commands_.drain([&](const LoopCommand& c) { core_.handle(c, *taken.frame); });
            core_.steer(*taken.frame, taken.available_at);
            core_.observe(*taken.frame);
            publishSnapshot(taken.frame);
        }
    }

    // Only with a source that sets the pace: a free-running one would keep real-time threads
    // busy on both cores and starve everything else.
    bool realTimePriorityWanted() const {
        return settings_.loop.realtime_priority && devices_.source_sets_the_pace;
    }

    void publishSnapshot(const camera::FramePtr& frame, bool notify_observer = true) {
        std::shared_ptr<LoopSnapshot> snapshot = snapshots_.acquire();
        core_.fillSnapshot(*snapshot);
        if (frame)
            last_frame_ = frame;
        snapshot->frame = last_frame_;
        snapshot->simulation = source_is_simulation_;
        snapshot->source_description = source_description_;
        snapshot->coil_description = coil_description_;
        snapshot->scheduling = scheduling_;
        if (capture_->priority == CapturePriority::Normal)
            snapshot->scheduling += "; capture thread: normal priority";
        snapshot->loop_ended = ended_;
        snapshot->statistics.frames_dropped =
            capture_->slot->dropped() + capture_->camera->droppedFrames();
        if (!end_message_.empty())
            snapshot->message = end_message_;
        // The end-of-stream and the after-stop snapshots carry no new frame: not counted.
        // (statistics.fps comes from LoopCore: measured from the frames' timestamps.)
        if (frame)
            ++frames_processed_;
        snapshot->statistics.frames_processed = frames_processed_;
        std::shared_ptr<const LoopSnapshot> published = std::move(snapshot);
        handOver(published);
        if (observer_ && notify_observer)
            observer_(published);
    }

    // The newest snapshot to the readers of latestSnapshot(). The loop thread only tries the
    // lock a reader holds for a pointer copy: with a reader preempted while holding it (the GUI
    // thread on a busy core) the snapshot waits for the next try (the next frame, or the next
    // heartbeat while no frame comes) and the readers see the previous one meanwhile; the loop
    // never waits. The last one (loop_ended) is always handed over: nothing follows it, and
    // the coils are at zero by then.
    void handOver(std::shared_ptr<const LoopSnapshot> published) {
        std::unique_lock lock(snapshot_mutex_, std::try_to_lock);
        if (!lock.owns_lock() && ended_)
            lock.lock();
        if (!lock.owns_lock()) {
            not_handed_over_ = std::move(published);
            return;
        }
        snapshot_ = std::move(published);
        not_handed_over_.reset();
    }
    void retryHandOver() {
        if (not_handed_over_)
            handOver(not_handed_over_);
    }

    Devices devices_;  // its camera is in capture_
    PipelineSettings settings_;
    LoopCore core_;
    // The caller's threads' own copy of the labels (the loop thread uses core_'s).
    LoopEvents events_;
    SnapshotPool snapshots_;

    std::atomic<bool> running_{false};
    bool started_{false};
    bool source_pushes_{false};  // set by start() before the loop thread exists
    std::atomic<bool> stopping_{false};
    std::atomic<bool> emergency_requested_{false};
    std::thread capture_thread_;
    std::thread loop_thread_;

    CommandInbox commands_;

    // Readers hold it for a shared_ptr copy; the loop thread only tries it (handOver).
    mutable std::mutex snapshot_mutex_;
    std::shared_ptr<const LoopSnapshot> snapshot_;
    camera::FramePtr last_frame_;  // the newest frame published (the loop thread's, then stop's)
    std::shared_ptr<const LoopSnapshot> not_handed_over_;  // the loop thread's (handOver)
    std::function<void(const std::shared_ptr<const LoopSnapshot>&)> observer_;

    const std::string source_description_;
    const std::string coil_description_;
    const bool source_is_simulation_;
    const std::shared_ptr<CaptureShared> capture_;
    std::string end_message_;
    // Set by the loop thread at the end of the stream, or by stop() after joining it.
    bool ended_{false};
    std::string scheduling_;  // the loop thread's own; it alone touches it
    std::uint64_t frames_processed_{0};
};

ClosedLoop::ClosedLoop(Devices devices, PipelineSettings settings)
    : impl_(std::make_unique<Impl>(std::move(devices), std::move(settings))) {}
ClosedLoop::~ClosedLoop() = default;
void ClosedLoop::start() {
    impl_->start();
}
void ClosedLoop::stop() {
    impl_->stop();
}
bool ClosedLoop::running() const {
    return impl_->running();
}
Result<void> ClosedLoop::post(LoopCommand command) {
    return impl_->post(std::move(command));
}
void ClosedLoop::emergencyStop() noexcept {
    impl_->emergencyStop();
}
std::shared_ptr<const LoopSnapshot> ClosedLoop::latestSnapshot() const {
    return impl_->latestSnapshot();
}
void ClosedLoop::setFrameObserver(
    std::function<void(const std::shared_ptr<const LoopSnapshot>&)> observer) {
    impl_->setFrameObserver(std::move(observer));
}
const PipelineSettings& ClosedLoop::settings() const {
    return impl_->settings();
}
std::shared_ptr<DeviceEventLog> ClosedLoop::events() const {
    return impl_->events();
}

}  // namespace microsteer::pipeline
