#pragma once
// The running loop: a capture thread publishes the newest frame into a latest-value slot;
// the loop thread tracks, controls and commands the coils once per frame; observers read
// snapshots. Nothing on the frame path waits for the GUI, the disk or an observer's lock.
//
// Lifetime: construct with open devices, start() (once), and stop() (or destroy): stop ends
// the loop, safe-stops the coils, and joins the loop thread. The capture thread is joined
// too, unless the source's grab() does not return within a second (a device hanging in a
// read): then it is left to finish on its own, with its own share of the source, so that
// stopping never hangs.

#include <functional>
#include <memory>

#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LoopCommand.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

class ClosedLoop {
  public:
    ClosedLoop(Devices devices, PipelineSettings settings);
    ~ClosedLoop();
    ClosedLoop(const ClosedLoop&) = delete;
    ClosedLoop& operator=(const ClosedLoop&) = delete;

    // Starts the threads; a second call does nothing, also after stop().
    void start();
    // Idempotent. Zeroes the coils before it returns; returns within about a second.
    void stop();
    bool running() const;

    // Any thread; never blocks on the loop, and the loop never waits for it: a bounded
    // lock-free queue the loop drains once a frame (producers serialise among themselves for
    // one push). A full queue refuses the command (Transient, the message says why).
    Result<void> post(LoopCommand command);
    // Coils to zero and disarm at once, from the calling thread; the loop stays disarmed
    // until an explicit Arm. noexcept: callable from any failure path.
    void emergencyStop() noexcept;

    // The newest snapshot (nullptr before the first frame). Cheap: a shared_ptr copy.
    std::shared_ptr<const LoopSnapshot> latestSnapshot() const;

    // Called on the loop thread after each frame, with that frame's snapshot (for the
    // recorder and for tests). Set before start(); must not block.
    void setFrameObserver(std::function<void(const std::shared_ptr<const LoopSnapshot>&)> observer);

    const PipelineSettings& settings() const;
    // The session's device event log (Devices::events, or the loop's own): arm, disarm,
    // faults, stalls, e-stops, the end of the source. Thread-safe to read at any time.
    std::shared_ptr<DeviceEventLog> events() const;

  private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace microsteer::pipeline
