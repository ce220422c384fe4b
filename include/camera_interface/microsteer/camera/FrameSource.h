#pragma once
// Where frames come from: the simulated microscope (default), an OpenCV camera, a video file,
// an image sequence, a GenICam camera, or the replay of a recording.
//
// A FrameSource is open from construction (factories return an error instead of a half-open
// object) and closes in its destructor.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "microsteer/camera/Frame.h"
#include "microsteer/camera/LatestFrameSlot.h"
#include "microsteer/core/Result.h"

namespace microsteer::camera {

class FrameSource {
  public:
    virtual ~FrameSource() = default;
    FrameSource(const FrameSource&) = delete;
    FrameSource& operator=(const FrameSource&) = delete;

    // Waits at most `timeout` for the next frame. Errors: Timeout (nothing yet), EndOfStream
    // (a file or sequence is finished: not a failure), Disconnected (camera lost), Fatal.
    virtual Result<FramePtr> grab(std::chrono::milliseconds timeout) = 0;

    // A push source (a camera whose own acquisition thread receives the frames) publishes every
    // later frame straight into `slot`, the one its consumer waits on, and returns true; what it
    // had received and nobody took (a frame, the end of the stream) moves there too. Its
    // consumer then takes frames from the slot instead of calling grab(): no second thread and
    // no second slot in between. A pull source returns false: its consumer grabs it on a
    // thread of its own (ClosedLoop's capture thread), which publishes into the slot.
    virtual bool attach(const std::shared_ptr<LatestFrameSlot>& slot) {
        (void)slot;
        return false;
    }

    // A one-line description naming the source, e.g. "video file run.avi (640x480, 30 fps)".
    virtual std::string describe() const = 0;

    // Frames per second the source promises, when it knows.
    virtual std::optional<double> nominalFps() const = 0;

    // Frames this source had to discard because the consumer was slower (newest-frame-only
    // sources) or the device reported incomplete frames. 0 for sources that never drop.
    virtual std::uint64_t droppedFrames() const { return 0; }

    // True for the simulated microscope, so the window can say SIMULATION.
    virtual bool isSimulation() const { return false; }

  protected:
    FrameSource() = default;
};

}  // namespace microsteer::camera
