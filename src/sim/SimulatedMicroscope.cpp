#include "microsteer/sim/SimulatedMicroscope.h"

#include <opencv2/imgproc.hpp>

#include <sstream>
#include <thread>
#include <utility>

#include "DeriveSeed.h"

namespace microsteer::sim {

namespace {

// More frames than this alive at once (a long recording queue) get unpooled buffers.
constexpr std::size_t kPoolCapacity = 8;

}  // namespace

SimulatedMicroscope::SimulatedMicroscope(std::shared_ptr<World> world,
                                         const SimulationSettings& settings)
    : world_(std::move(world))
    , settings_((settings.validate(), settings))
    , frame_period_s_(1.0 / settings_.fps)
    , mount_(settings_.cameraMount())
    , renderer_(settings_)
    , fault_rng_(deriveSeed(settings_.seed, SeedStream::Camera)) {
    mono_pool_.reserve(kPoolCapacity);
    colour_pool_.reserve(kPoolCapacity);
}

std::string SimulatedMicroscope::describe() const {
    std::ostringstream s;
    s << "simulated microscope (" << settings_.width_px << "x" << settings_.height_px << " @ "
      << settings_.fps << " fps, seed " << settings_.seed;
    if (!mount_.identity()) {
        s << ", camera turned " << settings_.camera_rotation_deg << " deg"
          << (settings_.camera_mirror ? " and mirrored" : "");
    }
    s << ")";
    return s.str();
}

void SimulatedMicroscope::seenThroughTheMount(GroundTruth& truth) const {
    if (mount_.identity())
        return;
    mount_.toCamera(truth);
    const ImageToLab geometry = settings_.imageToLab();
    const double w = settings_.width_px;
    const double h = settings_.height_px;
    for (ParticleTruth& p : truth.particles) {
        const PixelVec px = geometry.toPixels(p.position_um);
        p.in_view = px.x >= -0.5 && px.x < w - 0.5 && px.y >= -0.5 && px.y < h - 0.5;
    }
}

cv::Mat SimulatedMicroscope::acquireBuffer(std::vector<cv::Mat>& pool, int type) {
    for (cv::Mat& m : pool) {
        // refcount 1: only the pool holds it, and only this thread hands it out.
        if (m.u != nullptr && CV_XADD(&m.u->refcount, 0) == 1) {
            return m;
        }
    }
    cv::Mat fresh(settings_.height_px, settings_.width_px, type);
    if (pool.size() < kPoolCapacity) {
        pool.push_back(fresh);
    }
    return fresh;
}

Result<camera::FramePtr> SimulatedMicroscope::grab(std::chrono::milliseconds timeout) {
    const auto period = std::chrono::duration_cast<SteadyClock::duration>(Seconds(frame_period_s_));
    if (settings_.realtime && !start_) {
        start_ = SteadyClock::now();
    }
    for (;;) {
        const std::uint64_t sequence = next_sequence_;
        SteadyTime due{};
        if (settings_.realtime) {
            due = *start_ + period * static_cast<std::int64_t>(sequence + 1);
            const SteadyTime now = SteadyClock::now();
            if (due > now + timeout) {
                std::this_thread::sleep_for(timeout);
                return makeError(ErrorCategory::Timeout,
                                 "simulated microscope: no frame within the timeout");
            }
            if (due + period <= now) {
                // The consumer fell behind: this exposure is overwritten by the next one.
                world_->advance(frame_period_s_);
                ++next_sequence_;
                dropped_.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            // Wait first, render after, as a camera exposes at its due time and reads out after.
            // Rendering ahead, right after handing over the previous frame, holds a core just
            // when the loop thread wakes up for that frame: on two cores that delayed the coil
            // command by the whole render (2.5 ms). It also let the world advance before the
            // loop's command for the previous frame could reach it.
            std::this_thread::sleep_until(due);
        }
        world_->advance(frame_period_s_);
        ++next_sequence_;
        if (settings_.drop_frame_probability > 0.0 &&
            unit_(fault_rng_) < settings_.drop_frame_probability) {
            dropped_.fetch_add(1, std::memory_order_relaxed);
            continue;
        }
        const bool late = settings_.late_frame_probability > 0.0 &&
                          unit_(fault_rng_) < settings_.late_frame_probability;
        const auto delay =
            late ? std::chrono::duration_cast<SteadyClock::duration>(settings_.late_by)
                 : SteadyClock::duration::zero();

        auto frame = std::make_shared<camera::Frame>();
        frame->sequence = sequence;
        frame->ground_truth.emplace();
        world_->groundTruth(*frame->ground_truth);
        seenThroughTheMount(*frame->ground_truth);
        frame->source_time_s = frame->ground_truth->time_s;
        cv::Mat mono =
            acquireBuffer(mono_pool_, settings_.camera_bit_depth > 8 ? CV_16UC1 : CV_8UC1);
        renderer_.render(*frame->ground_truth, mono);
        if (settings_.color == SimulatedColor::Bgr8) {
            cv::Mat colour = acquireBuffer(colour_pool_, CV_8UC3);
            cv::cvtColor(mono, colour, cv::COLOR_GRAY2BGR);
            frame->image = colour;
        } else {
            frame->image = mono;
        }
        if (settings_.realtime) {
            std::this_thread::sleep_until(due + delay);
            frame->capture_time = due;
            frame->arrival_time = SteadyClock::now();
        } else {
            // As fast as possible: the frame arrives now, its exposure was `delay` earlier.
            frame->arrival_time = SteadyClock::now();
            frame->capture_time = frame->arrival_time - delay;
        }
        return camera::FramePtr(std::move(frame));
    }
}

}  // namespace microsteer::sim
