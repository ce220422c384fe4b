#pragma once
// Runs the loop on the caller's thread, one frame per step(): grab, apply commands, steer,
// observe. With the simulated microscope in as-fast-as-possible mode this is deterministic
// from the seed and as fast as the CPU allows: the CLI's scripted runs, the trial harness and
// the closed-loop tests use it. The threaded ClosedLoop runs the very same LoopCore.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LoopCommand.h"
#include "microsteer/pipeline/LoopCore.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

class LockstepRunner {
  public:
    // Throws std::invalid_argument when the coil settings cannot be used (start-up only).
    LockstepRunner(Devices devices, PipelineSettings settings);
    ~LockstepRunner();  // safe-stops the coils
    LockstepRunner(const LockstepRunner&) = delete;
    LockstepRunner& operator=(const LockstepRunner&) = delete;

    // Applied before the next frame is processed.
    void post(LoopCommand command);
    void emergencyStop() noexcept;
    // The run is over: coils to zero (and the event log says so when they were armed). The
    // telemetry keeps the last frame's state, for the run's summary.
    void stopCoils() noexcept;

    // Asked between the slices of the wait for a frame; true ends the wait (a signal).
    using Interrupted = std::function<bool()>;

    // Processes one frame. The frame is waited for in slices of at most 50 ms, so that
    // the frame watchdog runs meanwhile: no frame within its deadline (counted from the start
    // of this step) safe-stops the coils and latches the fault "camera stalled" (Timeout
    // error). Errors from the source end the run (EndOfStream at the end of a file); on any
    // error the coils are safe-stopped first. `interrupted` returning true ends the wait with
    // a Transient error and leaves the coils as they are (the caller is about to stop).
    // Nothing thrown while processing the frame leaves here before the coils are at zero.
    Result<void> step(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000),
                      const Interrupted& interrupted = {});

    // The newest frame and what the loop made of it (filled on demand, not every step).
    const camera::Frame* lastFrame() const { return last_frame_.get(); }
    const TelemetrySample& telemetry() const { return core_.telemetry(); }
    void fillSnapshot(LoopSnapshot& out) const;
    const LoopCore& core() const { return core_; }
    Devices& devices() { return devices_; }
    // The session's device event log (Devices::events, or the runner's own).
    const std::shared_ptr<DeviceEventLog>& events() const { return devices_.events; }
    std::uint64_t framesProcessed() const { return frames_processed_; }
    // Images the source could not read (a corrupt file in a sequence): skipped, as the
    // threaded loop skips them, and counted with the dropped frames.
    std::uint64_t framesUnreadable() const { return frames_unreadable_; }
    const std::string& lastUnreadableMessage() const { return last_unreadable_message_; }

  private:
    Result<camera::FramePtr> waitForFrame(std::chrono::milliseconds timeout,
                                          const Interrupted& interrupted);
    void process(SteadyTime available_at);
    void awaitArming();
    // The source failed or ended: say so in the event log, under the source's label.
    void logSourceEnd(const Error& error);

    Devices devices_;
    PipelineSettings settings_;
    LoopCore core_;
    std::vector<LoopCommand> pending_;
    camera::FramePtr last_frame_;
    std::uint64_t frames_processed_{0};
    std::uint64_t frames_unreadable_{0};
    std::string last_unreadable_message_;
    bool coils_stopped_{false};
};

}  // namespace microsteer::pipeline
