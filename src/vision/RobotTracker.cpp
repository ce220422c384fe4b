#include "microsteer/vision/RobotTracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace microsteer::vision {

namespace {

// What the window's detection may find before duplicates are merged (both of the detector's
// bands, 256 each): reserved so that a crowded window does not allocate on the loop thread.
constexpr std::size_t kScratchCapacity = 512;
// Lost with more than this fraction of the robot's disc above threshold: something covers
// the place where it should be (an object too large or too odd to be detected as a bead).
constexpr double kOccludedCoverage = 0.5;

const Detection* nearest(PixelVec p, std::span<const Detection> detections, double max_dist_px) {
    const Detection* best = nullptr;
    double best_d2 = max_dist_px * max_dist_px;
    for (const Detection& d : detections) {
        const double d2 = (d.position_px - p).squaredNorm();
        if (d2 <= best_d2) {
            best_d2 = d2;
            best = &d;
        }
    }
    return best;
}

}  // namespace

RobotTracker::RobotTracker(DetectorSettings detector, RobotTrackerSettings settings)
    : detector_(detector), settings_(settings) {
    scratch_.reserve(kScratchCapacity);
}

bool RobotTracker::select(PixelVec click_px, std::span<const Detection> detections,
                          double radius_px) {
    const Detection* d = nearest(click_px, detections, radius_px);
    if (!d) {
        clear();
        return false;
    }
    startAt(d->position_px, d);
    return true;
}

void RobotTracker::selectNearest(PixelVec point_px, std::span<const Detection> detections) {
    const Detection* d = nearest(point_px, detections, std::numeric_limits<double>::infinity());
    if (!d) {
        clear();
        return;
    }
    startAt(d->position_px, d);
}

void RobotTracker::selectAt(PixelVec position_px) {
    startAt(position_px, nullptr);
}

void RobotTracker::startAt(PixelVec position_px, const Detection* detection) {
    selected_ = true;
    lost_ = false;
    have_time_ = false;
    occluder_count_ = 0;
    position_px_ = position_px;
    velocity_px_s_ = {};
    size_px_ = detection ? detection->size_px : 0.0;
    last_ = TrackUpdate{};
    last_.status = TrackStatus::Tracking;
    last_.position_px = position_px;
    if (detection)
        last_.detection = *detection;
}

void RobotTracker::rememberOccluders(PixelVec expected_px, double radius_px) {
    // Whatever is near the expected position at the moment the robot vanished is not the
    // robot. Only objects of the robot's size could be taken for it later; the others are
    // rejected by the size check anyway, and the robot itself may be among them (blurred or
    // merged, which is why it was not matched): it must stay re-acquirable.
    occluder_count_ = 0;
    for (const Detection& d : scratch_) {
        if (occluder_count_ == kMaxOccluders)
            break;
        if ((d.position_px - expected_px).squaredNorm() <= radius_px * radius_px &&
            sizeMatches(d)) {
            occluders_px_[occluder_count_++] = d.position_px;
        }
    }
}

bool RobotTracker::sizeMatches(const Detection& d) const {
    return size_px_ <= 0.0 ||
           std::abs(d.size_px - size_px_) <= settings_.max_size_change * size_px_;
}

void RobotTracker::followOccluders(double radius_px) {
    // Each remembered object moves to the nearest detection within radius_px (objects are at
    // least a diameter apart, so this is the same object); one not seen stays where it was.
    for (std::size_t i = 0; i < occluder_count_; ++i) {
        if (const Detection* d = nearest(occluders_px_[i], scratch_, radius_px))
            occluders_px_[i] = d->position_px;
    }
}

bool RobotTracker::isOccluder(PixelVec p_px, double radius_px) const {
    for (std::size_t i = 0; i < occluder_count_; ++i) {
        if ((occluders_px_[i] - p_px).squaredNorm() <= radius_px * radius_px)
            return true;
    }
    return false;
}

void RobotTracker::clear() {
    selected_ = false;
    lost_ = false;
    have_time_ = false;
    last_ = TrackUpdate{};
    last_roi_px_ = {};
}

TrackUpdate RobotTracker::update(const cv::Mat& image, double time_s) {
    TrackUpdate u;
    if (!selected_) {
        last_ = u;
        return u;
    }
    if (!have_time_) {
        // The first frame after a selection: nothing to predict from yet.
        have_time_ = true;
        last_seen_s_ = time_s;
    }
    last_time_s_ = time_s;
    const double since_seen_s = std::max(0.0, time_s - last_seen_s_);
    const PixelVec predicted = position_px_ + velocity_px_s_ * since_seen_s;
    const double d_px = detector_.diameter_px();
    const double radius_px =
        (lost_ ? settings_.reacquire_diameters : settings_.gate_diameters) * d_px;
    const double half_px = std::max(settings_.roi_half_diameters * d_px, radius_px + d_px);
    const bool in_view = predicted.x > -0.5 * d_px && predicted.y > -0.5 * d_px &&
                         predicted.x < image.cols - 1 + 0.5 * d_px &&
                         predicted.y < image.rows - 1 + 0.5 * d_px;

    const Detection* found = nullptr;
    scratch_.clear();
    last_roi_px_ = {};
    if (in_view)
        found = searchAround(image, predicted, radius_px, half_px);

    if (found) {
        if (since_seen_s > 0.0 && !lost_) {
            const PixelVec measured = (found->position_px - position_px_) / since_seen_s;
            velocity_px_s_ += (measured - velocity_px_s_) * settings_.velocity_alpha;
        } else {
            velocity_px_s_ = {};
        }
        position_px_ = found->position_px;
        occluder_count_ = 0;
        size_px_ = size_px_ > 0.0 ? size_px_ + 0.1 * (found->size_px - size_px_) : found->size_px;
        last_seen_s_ = time_s;
        lost_ = false;
        u.status = TrackStatus::Tracking;
        u.position_px = position_px_;
        u.velocity_px_s = velocity_px_s_;
        u.detection = *found;
        u.time_since_seen_s = 0.0;
    } else if (!lost_ && since_seen_s <= settings_.max_coast_s) {
        u.status = TrackStatus::Coasting;
        u.position_px = predicted;
        u.velocity_px_s = velocity_px_s_;
        u.time_since_seen_s = since_seen_s;
    } else {
        u = lostUpdate(predicted, since_seen_s, in_view);
    }
    last_ = u;
    return u;
}

const Detection* RobotTracker::searchAround(const cv::Mat& image, PixelVec predicted,
                                            double radius_px, double half_px) {
    // Detects in the ROI round the prediction; the nearest detection within the gate whose
    // size matches (and, while lost, that is not a remembered occluder) is the robot.
    const double d_px = detector_.diameter_px();
    const int x0 = static_cast<int>(std::lround(predicted.x - half_px));
    const int y0 = static_cast<int>(std::lround(predicted.y - half_px));
    const int side = static_cast<int>(std::lround(2.0 * half_px)) + 1;
    last_roi_px_ = cv::Rect(x0, y0, side, side) & cv::Rect(0, 0, image.cols, image.rows);
    // A frame the detector cannot read is treated like a frame without the robot.
    if (!detector_.detectInRegion(image, last_roi_px_, scratch_))
        return nullptr;
    if (lost_)
        followOccluders(d_px);
    const Detection* found = nullptr;
    double best_d2 = radius_px * radius_px;
    for (const Detection& d : scratch_) {
        const double d2 = (d.position_px - predicted).squaredNorm();
        if (d2 > best_d2)
            continue;
        if (lost_ && isOccluder(d.position_px, 0.25 * d_px))
            continue;
        if (!sizeMatches(d))
            continue;
        best_d2 = d2;
        found = &d;
    }
    return found;
}

TrackUpdate RobotTracker::lostUpdate(PixelVec predicted, double since_seen_s, bool in_view) {
    const double d_px = detector_.diameter_px();
    if (!lost_) {
        // Freeze the expectation where the robot was last predicted: re-acquisition looks
        // there, and an old velocity must not carry the search away.
        lost_ = true;
        position_px_ = predicted;
        velocity_px_s_ = {};
        rememberOccluders(predicted, settings_.reacquire_diameters * d_px);
    }
    TrackUpdate u;
    u.status = TrackStatus::Lost;
    u.position_px = position_px_;
    u.time_since_seen_s = since_seen_s;
    if (!in_view) {
        u.reason = LostReason::LeftView;
    } else if (nearest(predicted, scratch_, d_px) ||
               detector_.lastCoverage(predicted, 0.5 * d_px) >= kOccludedCoverage) {
        u.reason = LostReason::Occluded;
    } else {
        u.reason = LostReason::TooFaint;
    }
    return u;
}

}  // namespace microsteer::vision
