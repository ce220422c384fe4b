#include "PushFrameTarget.h"

#include <utility>

namespace microsteer::camera {

void PushFrameTarget::publish(FramePtr frame, SteadyTime available_at) {
    // Under the lock, so that a frame cannot land in the source's own slot after attach() has
    // moved what was there.
    const std::lock_guard lock(mutex_);
    current_->publish(std::move(frame), available_at);
}

void PushFrameTarget::publishEnd(Error end) {
    const std::lock_guard lock(mutex_);
    current_->publishEnd(std::move(end));
}

void PushFrameTarget::restart() {
    const std::lock_guard lock(mutex_);
    current_->clearEnd();
    current_->discardPending();
}

void PushFrameTarget::attach(const std::shared_ptr<LatestFrameSlot>& consumer) {
    const std::lock_guard lock(mutex_);
    if (!consumer || consumer == current_)
        return;
    current_->handOverTo(*consumer);
    current_ = consumer;
}

std::shared_ptr<LatestFrameSlot> PushFrameTarget::current() const {
    const std::lock_guard lock(mutex_);
    return current_;
}

Result<FramePtr> PushFrameTarget::grab(std::chrono::milliseconds timeout, const std::string& what) {
    return current()->grab(timeout, what);
}

}  // namespace microsteer::camera
