#pragma once
// A GenICam camera (USB3 Vision / GigE Vision) through Aravis 0.8, or Aravis's simulated
// camera. Settings go through GenICam features and every setter returns the value the camera
// actually took. A capture thread pops buffers from a small pool, copies the pixels once into
// the Frame and re-queues the buffer; only the newest frame is kept for grab() (or, once a
// consumer has attached its slot, published straight into that slot), and replaced frames,
// incomplete buffers and gaps in the camera's frame IDs count as drops.
//
// Frame::sequence is the camera's frame ID (unwrapped) counted from the first frame, so a gap
// in it is a frame the camera made and we did not deliver. Frame::capture_time is the
// hardware timestamp mapped onto the steady clock; Frame::arrival_time is when the capture
// thread got the completed buffer.
//
// Losing the camera (control channel lost, or the camera stops answering while no buffers
// come) turns grab() into Disconnected; open a new source to reconnect.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "microsteer/camera/FrameSource.h"
#include "microsteer/camera/GenicamSettings.h"

namespace microsteer::camera {

class GenicamSource final : public FrameSource {
  public:
    // device_id: as Aravis lists it (vendor-model-serial, or an IP address for GigE), empty for
    // the first camera, "fake" for Aravis's simulated camera.
    static Result<std::unique_ptr<GenicamSource>> open(const std::string& device_id,
                                                       const GenicamSettings& settings = {});
    ~GenicamSource() override;

    Result<FramePtr> grab(std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    std::optional<double> nominalFps() const override;
    std::uint64_t droppedFrames() const override;
    // The capture thread then publishes straight into `slot`.
    bool attach(const std::shared_ptr<LatestFrameSlot>& slot) override;

    // Each returns the value read back from the camera, or an error naming the feature and its
    // range. ROI, binning and pixel format change the payload: streaming restarts around them.
    Result<double> setExposure_us(double exposure_us);
    Result<double> setGain_dB(double gain_dB);
    Result<double> setFrameRate_fps(double frame_rate_fps);
    // Offsets and sizes are rounded down to the camera's increments.
    Result<GenicamRoi> setRoi(const GenicamRoi& roi);
    Result<int> setBinning(int factor);
    Result<std::string> setPixelFormat(const std::string& pixel_format);
    // Any float or integer feature by its GenICam name (e.g. "BlackLevel").
    Result<double> setFeature(const std::string& name, double value);

    Result<void> apply(const GenicamSettings& settings);
    GenicamAppliedSettings settings() const;
    std::vector<std::string> availablePixelFormats() const;
    const std::string& deviceId() const;

    // Incomplete buffers and gaps in frame IDs (part of droppedFrames()).
    std::uint64_t incompleteOrMissedFrames() const;

    class Impl;

  private:
    explicit GenicamSource(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace microsteer::camera
