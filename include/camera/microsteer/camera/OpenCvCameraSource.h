#pragma once
// A camera through OpenCV's videoio: a device index (V4L2 on Linux), a V4L2 device path, or a
// GStreamer pipeline ending in appsink. A capture thread reads continuously and keeps only the
// newest frame, so a slow consumer sees drops (counted), never stale frames; once a consumer
// has attached its slot (a ClosedLoop), the thread publishes into that slot directly.
//
// The destructor waits at most a second for that thread: a read can hang (V4L2 gives up after
// its own 10 s select timeout, a GStreamer pipeline may never return). It then leaves the
// thread to finish on its own; the thread owns a share of the capture, which closes when the
// read returns.

#include <memory>
#include <string>
#include <thread>
#include <variant>

#include "microsteer/camera/FrameSource.h"

namespace microsteer::camera {

class OpenCvCameraSource final : public FrameSource {
  public:
    // Either an index or a device path / GStreamer pipeline.
    using Device = std::variant<int, std::string>;

    static Result<std::unique_ptr<OpenCvCameraSource>> open(const Device& device);
    ~OpenCvCameraSource() override;

    Result<FramePtr> grab(std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    std::optional<double> nominalFps() const override;
    std::uint64_t droppedFrames() const override;
    // The capture thread then publishes straight into `slot`.
    bool attach(const std::shared_ptr<LatestFrameSlot>& slot) override;

    struct Capture;  // what the capture thread uses, shared with it

  private:
    explicit OpenCvCameraSource(std::shared_ptr<Capture> capture);

    std::shared_ptr<Capture> capture_;
    double fps_{0.0};
    std::string backend_;
    std::thread thread_;
};

}  // namespace microsteer::camera
