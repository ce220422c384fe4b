#include "microsteer/pipeline/LockstepRunner.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <thread>

#include "microsteer/pipeline/FieldCommanderFactory.h"

namespace microsteer::pipeline {

namespace {
// The longest single wait on the source: the frame watchdog and `interrupted` are looked at
// between two.
constexpr std::chrono::milliseconds kWaitSlice{50};
// How long a step waits for the coils to answer an Arm. Drivers answer (or fail) within their
// own timeout (an amplifier's arm_timeout, 3 s); this only bounds a driver that never does.
constexpr std::chrono::seconds kArmWaitLimit{10};
constexpr std::chrono::milliseconds kArmPoll{1};
}  // namespace

LockstepRunner::LockstepRunner(Devices devices, PipelineSettings settings)
    : devices_(std::move(devices))
    , settings_(std::move(settings))
    , core_(*devices_.coils, makeFieldCommanderOrThrow(settings_.coils, *devices_.coils),
            devices_.image_to_lab, settings_, frameWatchdogFor(devices_)) {
    core_.setEvents(loopEventsFor(devices_, settings_));
    core_.events().loop("start", EventSeverity::Info, "lockstep: one frame per step");
}

LockstepRunner::~LockstepRunner() {
    stopCoils();
}

void LockstepRunner::stopCoils() noexcept {
    if (!devices_.coils)
        return;
    devices_.coils->safeStop();
    if (coils_stopped_)
        return;  // said already; nothing stepped since
    coils_stopped_ = true;
    if (core_.armed())
        core_.events().coils("disarm", EventSeverity::Info, "the run is over: coils at zero");
    core_.events().loop("stop", EventSeverity::Info, "lockstep runner stopped");
}

void LockstepRunner::post(LoopCommand command) {
    pending_.push_back(std::move(command));
}

void LockstepRunner::emergencyStop() noexcept {
    core_.emergencyStop();
}

Result<void> LockstepRunner::step(std::chrono::milliseconds timeout,
                                  const Interrupted& interrupted) {
    coils_stopped_ = false;
    bool was_interrupted = false;
    const Interrupted asked = [&] { return was_interrupted = interrupted && interrupted(); };
    Result<camera::FramePtr> grabbed = waitForFrame(timeout, asked);
    if (!grabbed) {
        // A stall has stopped the coils already and says so; keep its reason.
        const bool stalled =
            core_.fault() && core_.fault()->reason == FieldOffReason::CameraStalled;
        if (!was_interrupted && !stalled) {
            logSourceEnd(grabbed.error());
            core_.emergencyStop();
        }
        return grabbed.error();
    }
    last_frame_ = std::move(grabbed.value());
    try {
        process(SteadyClock::now());
    } catch (const std::exception& e) {
        core_.loopFailed(e.what());
        return makeError(ErrorCategory::Fatal, std::string("the loop failed: ") + e.what());
    } catch (...) {
        core_.loopFailed("unknown exception");
        return makeError(ErrorCategory::Fatal, "the loop failed: unknown exception");
    }
    ++frames_processed_;
    return {};
}

Result<camera::FramePtr> LockstepRunner::waitForFrame(std::chrono::milliseconds timeout,
                                                      const Interrupted& interrupted) {
    // The caller's time between two steps is not the camera's fault: the watchdog counts from
    // here. (A field left on meanwhile is the coil driver's to stop: AmplifierDriver zeroes a
    // command that is not refreshed.)
    const SteadyTime start = SteadyClock::now();
    core_.restartFrameWatchdog(start);
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(start + timeout -
                                                                                SteadyClock::now());
        Result<camera::FramePtr> grabbed =
            devices_.camera->grab(std::clamp(left, std::chrono::milliseconds(0), kWaitSlice));
        if (grabbed)
            return grabbed;
        if (grabbed.error().category == ErrorCategory::Transient) {
            // One unreadable image: skip it and wait for the next, as the threaded loop does
            // (docs/camera.md). The frame watchdog still counts: skipping is not a frame.
            ++frames_unreadable_;
            last_unreadable_message_ = grabbed.error().message;
            core_.events().source("skip image", EventSeverity::Warning, last_unreadable_message_);
        } else if (grabbed.error().category != ErrorCategory::Timeout) {
            return grabbed;
        }
        const SteadyTime now = SteadyClock::now();
        if (core_.waitingForFrame(now))
            return makeError(ErrorCategory::Timeout, core_.message());
        if (now - start >= timeout)
            return makeError(ErrorCategory::Timeout, grabbed.error().message);
        if (interrupted())
            return makeError(ErrorCategory::Transient, "interrupted while waiting for a frame");
    }
}

void LockstepRunner::logSourceEnd(const Error& error) {
    if (error.category == ErrorCategory::EndOfStream)
        core_.events().source("end of stream", EventSeverity::Info, error.message);
    else if (error.category == ErrorCategory::Timeout)
        core_.events().source("no frame", EventSeverity::Fault, error.message);
    else
        core_.events().source("failed", EventSeverity::Fault, error.message);
}

void LockstepRunner::process(SteadyTime available_at) {
    for (const LoopCommand& c : pending_)
        core_.handle(c, *last_frame_);
    pending_.clear();
    awaitArming();
    core_.steer(*last_frame_, available_at);
    core_.observe(*last_frame_);
}

// Lockstep is synchronous: the step that handles an Arm waits here, on the caller's thread, for
// the coils' answer, so that it steers exactly as it did when arming blocked (simulated coils
// answer at once; an amplifier within its arm timeout). The threaded loop never waits: it
// steers with the field off until the answer comes (LoopCore::watchArming).
void LockstepRunner::awaitArming() {
    const SteadyTime give_up = SteadyClock::now() + kArmWaitLimit;
    while (core_.arming()) {
        if (SteadyClock::now() >= give_up) {
            core_.abandonArming("the coils did not answer the arm request within " +
                                std::to_string(kArmWaitLimit.count()) + " s");
            return;
        }
        std::this_thread::sleep_for(kArmPoll);
        core_.watchArming();
    }
}

void LockstepRunner::fillSnapshot(LoopSnapshot& out) const {
    core_.fillSnapshot(out);
    out.frame = last_frame_;
    out.simulation = devices_.camera->isSimulation();
    out.source_description = devices_.camera->describe();
    out.coil_description = devices_.coils->describe();
    out.statistics.frames_processed = frames_processed_;
    out.statistics.frames_dropped = devices_.camera->droppedFrames() + frames_unreadable_;
    // statistics.fps comes from LoopCore: measured from the frames' timestamps.
}

}  // namespace microsteer::pipeline
