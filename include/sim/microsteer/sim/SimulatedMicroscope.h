#pragma once
// The simulated camera: a FrameSource that advances the shared World by one frame period per
// grab(), renders it and hands out the frame with its ground truth.
//
// Realtime mode sleeps until each frame's due time on the steady clock and, like a real
// camera feeding a slow consumer, skips (and counts) frames whose successor is already due.
// Otherwise frames come as fast as the CPU allows. Fault knobs: dropped frames (a gap in the
// sequence) and late frames (arrival_time - capture_time = late_by).
//
// The world is seen through the camera's mount (SimulationSettings::cameraMount): the image
// and the ground truth with it are in the camera's lab frame, turned and mirrored against the
// world's coil axes as configured.
//
// Frame buffers come from a small pool: a buffer is reused only when no frame holding it is
// alive any more (OpenCV's reference count is 1), so published frames stay immutable and the
// steady state allocates no image memory.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "microsteer/camera/FrameSource.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {

class SimulatedMicroscope final : public camera::FrameSource {
  public:
    // Image geometry, optics, faults and pacing come from `settings` (normally the world's).
    SimulatedMicroscope(std::shared_ptr<World> world, const SimulationSettings& settings);

    Result<camera::FramePtr> grab(std::chrono::milliseconds timeout) override;
    std::string describe() const override;
    std::optional<double> nominalFps() const override { return settings_.fps; }
    std::uint64_t droppedFrames() const override {
        return dropped_.load(std::memory_order_relaxed);
    }
    bool isSimulation() const override { return true; }

    const World& world() const { return *world_; }

  private:
    cv::Mat acquireBuffer(std::vector<cv::Mat>& pool, int type);
    // The world's ground truth (coil axes) as this camera sees it.
    void seenThroughTheMount(GroundTruth& truth) const;

    std::shared_ptr<World> world_;
    const SimulationSettings settings_;
    const double frame_period_s_;
    const CameraMount mount_;
    BrightFieldRenderer renderer_;
    std::mt19937_64 fault_rng_;
    std::uniform_real_distribution<double> unit_{0.0, 1.0};
    std::uint64_t next_sequence_{0};
    std::optional<SteadyTime> start_;  // realtime: when frame "-1" was due
    std::atomic<std::uint64_t> dropped_{0};
    std::vector<cv::Mat> mono_pool_;
    std::vector<cv::Mat> colour_pool_;
};

}  // namespace microsteer::sim
