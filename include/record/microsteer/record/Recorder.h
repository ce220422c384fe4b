#pragma once
// Records a session: the annotated and/or raw video (each on its own encoder thread), the
// telemetry CSV (one row per camera frame, saying whether its video frame was written), the
// tracks CSV (trackpy's columns) and a JSON sidecar.
//
// What submit() does when the encoders are behind is RecordingSettings::backpressure: drop
// the frame's video and count it (a live source: the caller never waits), or wait for room
// (a free-running source: every frame is written). A write failure (unwritable folder, disk
// full, encoder error) stops the recording with an Error in status(); the caller carries on.
// Whatever happens, the files end with whole frames and rows, and the status and the sidecar
// say exactly what they hold. See docs/recording.md.

#include <filesystem>
#include <memory>
#include <span>
#include <string>

#include "microsteer/core/DeviceEvent.h"
#include "microsteer/core/Result.h"
#include "microsteer/record/RecordItem.h"
#include "microsteer/record/RecorderStatus.h"
#include "microsteer/record/RecordingSettings.h"

namespace microsteer::record {

class Recorder {
  public:
    // Creates the folder, checks the encoder, writes the sidecar's start and starts the
    // recorder thread. `settings_json` is the session's settings as JSON (copied into the
    // sidecar; empty or invalid JSON is stored as a string).
    static Result<std::unique_ptr<Recorder>> start(const RecordingSettings& settings,
                                                   std::string settings_json);
    // Stops (as stop()) if still recording.
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // Thread-safe. DropVideoFrames: never blocks. WaitForRecorder: blocks while the encoders
    // are lossless_queue_capacity frames behind (at most max_wait, then the recording stops
    // with an error). False when the frame's video was dropped or the recording has stopped.
    bool submit(RecordItem item);
    // Thread-safe, never blocks for long: device events for <stem>-events.csv (written with
    // the telemetry when the recording has a telemetry CSV, in the order given; the caller
    // passes each event once). Events after the recording stopped are counted as dropped.
    void addEvents(std::span<const DeviceEvent> events);
    // Thread-safe, cheap.
    RecorderStatus status() const;
    // Writes what is queued, closes the videos, rewrites the sidecar with the end statistics.
    // Idempotent; returns the error that stopped the recording early, if any.
    Result<void> stop();

    // The common stem of every file of this recording, e.g. <folder>/microsteer-20261213-014502.
    const std::filesystem::path& stem() const;

    class Impl;
    // Use start(); public only so that start() can use std::make_unique.
    explicit Recorder(std::unique_ptr<Impl> impl);

  private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace microsteer::record
