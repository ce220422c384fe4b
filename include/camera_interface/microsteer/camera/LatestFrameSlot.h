#pragma once
// The one hand-over of frames from the thread that receives them to the thread that uses
// them: a latest-value slot. The producer never waits (beyond a short lock): a frame nobody
// has taken yet is replaced by the newer one and counted as dropped, so the consumer always
// gets the newest frame, never a stale one. The consumer waits with a timeout (the loop's
// heartbeat) and is woken at once by a frame, by the end of the stream or by interrupt().
//
// A push source (a camera with its own acquisition thread) publishes straight into the slot
// of the loop that reads it (FrameSource::attach); a pull source is grabbed by a capture
// thread that publishes here. Either way a frame passes through exactly one slot. Nothing
// here allocates: frames move in and out as shared pointers.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "microsteer/camera/Frame.h"
#include "microsteer/core/Clock.h"
#include "microsteer/core/Result.h"

namespace microsteer::camera {

class LatestFrameSlot {
  public:
    // A frame that became available at `available_at` (where the loop's latency starts).
    // Returns true when it replaced a frame nobody had taken (that one is dropped).
    bool publish(FramePtr frame, SteadyTime available_at) {
        bool replaced = false;
        {
            const std::lock_guard lock(mutex_);
            replaced = frame_ != nullptr;
            if (replaced)
                ++dropped_;
            ++published_;
            frame_ = std::move(frame);
            available_at_ = available_at;
        }
        changed_.notify_one();
        return replaced;
    }

    // Publishes only into a slot that has never had a frame: a frame held back from before the
    // consumer attached is older than any frame the slot has had. Returns true if published.
    bool publishIfFirst(FramePtr frame, SteadyTime available_at) {
        {
            const std::lock_guard lock(mutex_);
            if (published_ != 0)
                return false;
            ++published_;
            frame_ = std::move(frame);
            available_at_ = available_at;
        }
        changed_.notify_one();
        return true;
    }

    // Ends the stream (end of file, camera lost): once no frame is pending, take() reports
    // `end` until clearEnd().
    void publishEnd(Error end) {
        {
            const std::lock_guard lock(mutex_);
            end_ = std::move(end);
        }
        changed_.notify_all();
    }
    void clearEnd() {
        const std::lock_guard lock(mutex_);
        end_.reset();
    }

    // Forgets a pending frame without counting it as a drop (its format is obsolete after a
    // reconfiguration of the camera).
    void discardPending() {
        const std::lock_guard lock(mutex_);
        frame_.reset();
    }

    // The consumer is stopping: wakes a waiting take() now, and every later take() returns at
    // once, empty.
    void interrupt() {
        {
            const std::lock_guard lock(mutex_);
            interrupted_ = true;
        }
        changed_.notify_all();
    }

    struct Taken {
        FramePtr frame;  // null on a timeout, at the end, or once interrupted
        SteadyTime available_at{};
        std::optional<Error> end;  // set once the stream has ended and no frame is pending
    };
    // Waits at most `timeout` for a frame newer than the last one taken.
    Taken take(std::chrono::milliseconds timeout) {
        std::unique_lock lock(mutex_);
        changed_.wait_for(lock, timeout,
                          [this] { return frame_ != nullptr || end_.has_value() || interrupted_; });
        Taken taken;
        taken.frame = std::exchange(frame_, nullptr);
        taken.available_at = available_at_;
        if (!taken.frame && end_)
            taken.end = end_;
        return taken;
    }

    // take() as FrameSource::grab() answers: the frame, the end, or Timeout naming `what`.
    Result<FramePtr> grab(std::chrono::milliseconds timeout, const std::string& what) {
        Taken taken = take(timeout);
        if (taken.frame)
            return std::move(taken.frame);
        if (taken.end)
            return *std::move(taken.end);
        return makeError(ErrorCategory::Timeout,
                         what + ": no frame within " + std::to_string(timeout.count()) + " ms");
    }

    // Moves a pending frame (not counted as a drop) and the end of the stream into `consumer`:
    // what a push source has received before a consumer attached its own slot.
    void handOverTo(LatestFrameSlot& consumer) {
        bool moved = false;
        {
            const std::scoped_lock lock(mutex_, consumer.mutex_);
            if (frame_) {
                consumer.frame_ = std::exchange(frame_, nullptr);
                consumer.available_at_ = available_at_;
                ++consumer.published_;
                moved = true;
            }
            if (end_) {
                consumer.end_ = std::exchange(end_, std::nullopt);
                moved = true;
            }
        }
        if (moved)
            consumer.changed_.notify_all();
    }

    // Frames replaced before anyone took them.
    std::uint64_t dropped() const {
        const std::lock_guard lock(mutex_);
        return dropped_;
    }
    // Frames put into this slot (by publish() or handOverTo()): each is one hand-over.
    std::uint64_t published() const {
        const std::lock_guard lock(mutex_);
        return published_;
    }

  private:
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    FramePtr frame_;
    SteadyTime available_at_{};
    std::optional<Error> end_;
    bool interrupted_{false};
    std::uint64_t dropped_{0};
    std::uint64_t published_{0};
};

}  // namespace microsteer::camera
