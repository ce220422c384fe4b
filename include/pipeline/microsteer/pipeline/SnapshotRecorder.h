#pragma once
// Records a running loop: turns each LoopSnapshot into a record::RecordItem (with the overlay
// scene the screen shows, built by the one overlay builder) and hands it to the recorder.
// The source decides what happens when the encoders are behind: a live one (a camera, the
// simulator in real time, a recording played at its rate) never waits for the disk, and the
// frames the recorder cannot take lose their video (counted; their telemetry rows stay); a
// free-running one (a file, an image sequence, a replay, the fast simulator) waits, so every
// frame is written and the loop computes exactly what it computes without recording.
// The CLI's --record/--log and the GUI's record button both use it.

#include <memory>
#include <optional>

#include "microsteer/core/DeviceEventLog.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/pipeline/OverlayBuilder.h"
#include "microsteer/pipeline/PipelineSettings.h"
#include "microsteer/record/Recorder.h"

namespace microsteer::pipeline {

class SnapshotRecorder {
  public:
    // The sidecar gets `settings` as JSON; the backpressure follows sourceSetsThePace(settings)
    // (whatever `recording` says). Errors name the folder and what is wrong.
    // `events`: the session's device event log; the recording's events CSV gets every event
    // after sequence `events_after` (0: the whole session so far, as the CLI wants; the
    // window passes the log's lastSequence(): from the press of the record button).
    static Result<std::unique_ptr<SnapshotRecorder>> start(
        record::RecordingSettings recording, const PipelineSettings& settings,
        std::shared_ptr<const DeviceEventLog> events = nullptr, std::uint64_t events_after = 0);

    // Call from the thread that produces snapshots (the loop's frame observer, or the
    // lockstep loop, which then waits here while the encoders are behind). Hands the device
    // events logged since the previous call to the recorder too.
    void record(const LoopSnapshot& snapshot);
    record::RecorderStatus status() const { return recorder_->status(); }
    // The events logged up to now, then the recorder's own stop.
    Result<void> stop();
    const std::filesystem::path& stem() const { return recorder_->stem(); }
    record::Backpressure backpressure() const { return backpressure_; }

    SnapshotRecorder(std::unique_ptr<record::Recorder> recorder, bool annotated,
                     record::Backpressure backpressure);

  private:
    void handOverEvents();

    std::unique_ptr<record::Recorder> recorder_;
    bool annotated_;
    record::Backpressure backpressure_;
    OverlayStyle style_{};
    std::optional<DeviceEventCursor> events_;
};

}  // namespace microsteer::pipeline
