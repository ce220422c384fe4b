#include "microsteer/pipeline/SnapshotRecorder.h"

#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/SettingsJson.h"

namespace microsteer::pipeline {

Result<std::unique_ptr<SnapshotRecorder>> SnapshotRecorder::start(
    record::RecordingSettings recording, const PipelineSettings& settings,
    std::shared_ptr<const DeviceEventLog> events, std::uint64_t events_after) {
    recording.backpressure = sourceSetsThePace(settings) ? record::Backpressure::DropVideoFrames
                                                         : record::Backpressure::WaitForRecorder;
    Result<std::unique_ptr<record::Recorder>> recorder =
        record::Recorder::start(recording, toJson(settings));
    if (!recorder)
        return recorder.error();
    auto snapshot_recorder = std::make_unique<SnapshotRecorder>(
        std::move(recorder.value()), recording.annotated_video, recording.backpressure);
    if (events)
        snapshot_recorder->events_.emplace(std::move(events), events_after);
    return snapshot_recorder;
}

Result<void> SnapshotRecorder::stop() {
    handOverEvents();
    return recorder_->stop();
}

void SnapshotRecorder::handOverEvents() {
    if (!events_)
        return;
    // Nothing new (almost every frame): one atomic load, no allocation.
    if (events_->log()->lastSequence() == events_->afterSequence())
        return;
    const std::vector<DeviceEvent> events = events_->poll();
    recorder_->addEvents(events);
}

SnapshotRecorder::SnapshotRecorder(std::unique_ptr<record::Recorder> recorder, bool annotated,
                                   record::Backpressure backpressure)
    : recorder_(std::move(recorder)), annotated_(annotated), backpressure_(backpressure) {}

void SnapshotRecorder::record(const LoopSnapshot& snapshot) {
    handOverEvents();
    if (!snapshot.frame)
        return;
    record::RecordItem item;
    item.frame = snapshot.frame;
    item.telemetry = snapshot.telemetry;
    item.particles = snapshot.particles;
    item.simulation = snapshot.simulation;
    if (annotated_) {
        auto scene = std::make_shared<OverlayScene>();
        buildOverlayScene(snapshot, style_, *scene);
        item.overlay = std::move(scene);
    }
    recorder_->submit(std::move(item));
}

}  // namespace microsteer::pipeline
