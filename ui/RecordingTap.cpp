#include "RecordingTap.h"

#include <utility>

namespace microsteer::ui {

void RecordingTap::observe(const pipeline::LoopSnapshot& snapshot) {
    // Record outside the lock: a slow record() must not hold up a start or stop.
    std::shared_ptr<pipeline::SnapshotRecorder> current = recorder();
    if (current) {
        current->record(snapshot);
    }
}

void RecordingTap::setRecorder(std::shared_ptr<pipeline::SnapshotRecorder> recorder) {
    std::lock_guard lock(mutex_);
    recorder_ = std::move(recorder);
}

std::shared_ptr<pipeline::SnapshotRecorder> RecordingTap::recorder() const {
    std::lock_guard lock(mutex_);
    return recorder_;
}

}  // namespace microsteer::ui
