#pragma once
// A source whose first frame was already grabbed (to learn the image size before the loop
// starts) delivers that frame first, then carries on with the wrapped source. Attached to the
// loop's slot, a push source's frame goes there only if the camera has delivered none since
// (a newer one is what the loop wants).

#include <memory>

#include "microsteer/camera/FrameSource.h"

namespace microsteer::pipeline {

class PrimedFrameSource final : public camera::FrameSource {
  public:
    PrimedFrameSource(std::unique_ptr<camera::FrameSource> source, camera::FramePtr first)
        : source_(std::move(source)), first_(std::move(first)) {}

    Result<camera::FramePtr> grab(std::chrono::milliseconds timeout) override {
        if (first_)
            return std::move(first_);
        return source_->grab(timeout);
    }
    bool attach(const std::shared_ptr<camera::LatestFrameSlot>& slot) override {
        if (!slot || !source_->attach(slot))
            return false;  // a pull source: the frame stays here for grab()
        if (first_)
            slot->publishIfFirst(std::move(first_), SteadyClock::now());
        return true;
    }
    std::string describe() const override { return source_->describe(); }
    std::optional<double> nominalFps() const override { return source_->nominalFps(); }
    std::uint64_t droppedFrames() const override { return source_->droppedFrames(); }
    bool isSimulation() const override { return source_->isSimulation(); }

  private:
    std::unique_ptr<camera::FrameSource> source_;
    camera::FramePtr first_;
};

}  // namespace microsteer::pipeline
