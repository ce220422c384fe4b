#pragma once
// Where a push source (a camera with its own acquisition thread) puts its frames: into a slot
// of its own, which its grab() reads, until a consumer attaches the slot it waits on; from then
// on each frame goes straight into the consumer's slot, with no thread in between
// (FrameSource::attach).

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "microsteer/camera/LatestFrameSlot.h"

namespace microsteer::camera {

class PushFrameTarget {
  public:
    PushFrameTarget() : own_(std::make_shared<LatestFrameSlot>()), current_(own_) {}

    // On the acquisition thread.
    void publish(FramePtr frame, SteadyTime available_at);
    void publishEnd(Error end);
    // Streaming restarts (a reconfigured camera): no end, and no frame of the old format.
    void restart();

    // From now on frames go into `consumer`; what is pending here moves there first.
    void attach(const std::shared_ptr<LatestFrameSlot>& consumer);

    // The source's grab(): from whichever slot frames go to now.
    Result<FramePtr> grab(std::chrono::milliseconds timeout, const std::string& what);

    // Frames replaced in the source's own slot, before a consumer attached; after that the
    // consumer's slot counts them.
    std::uint64_t droppedBeforeAttach() const { return own_->dropped(); }

  private:
    std::shared_ptr<LatestFrameSlot> current() const;

    const std::shared_ptr<LatestFrameSlot> own_;
    // Taken by the acquisition thread for each frame and by attach(), never by the consumer,
    // so the consumer waits only on its own slot's lock.
    mutable std::mutex mutex_;
    std::shared_ptr<LatestFrameSlot> current_;
};

}  // namespace microsteer::camera
