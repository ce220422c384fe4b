#pragma once
// The one frame observer a loop gets before it starts: forwards each snapshot to whichever
// recorder is current, so recording can start and stop at any time while the loop runs.
// The lock only guards swapping a shared_ptr; recording itself never blocks (the recorder
// drops frames it cannot queue).

#include <memory>
#include <mutex>

#include "microsteer/pipeline/SnapshotRecorder.h"

namespace microsteer::ui {

class RecordingTap {
  public:
    // On the loop thread, after each frame.
    void observe(const pipeline::LoopSnapshot& snapshot);
    // nullptr stops forwarding; the caller stops the old recorder.
    void setRecorder(std::shared_ptr<pipeline::SnapshotRecorder> recorder);
    std::shared_ptr<pipeline::SnapshotRecorder> recorder() const;

  private:
    mutable std::mutex mutex_;
    std::shared_ptr<pipeline::SnapshotRecorder> recorder_;
};

}  // namespace microsteer::ui
