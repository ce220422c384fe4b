#include "microsteer/control/PathFollower.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "microsteer/control/PathTools.h"

namespace microsteer::control {

void PathFollower::reserve(std::size_t max_nodes) {
    nodes_.reserve(max_nodes);
    cumulative_um_.reserve(max_nodes);
}

void PathFollower::setPath(std::span<const LabVec_um> nodes) {
    nodes_.assign(nodes.begin(), nodes.end());
    cumulative_um_.assign(nodes_.size(), 0.0);
    for (std::size_t i = 1; i < nodes_.size(); ++i) {
        cumulative_um_[i] = cumulative_um_[i - 1] + (nodes_[i] - nodes_[i - 1]).norm();
    }
    node_ = 0;
    progress_um_ = 0.0;
    segment_ = 0;
    finished_ = false;
}

void PathFollower::clear() {
    nodes_.clear();
    cumulative_um_.clear();
    node_ = 0;
    progress_um_ = 0.0;
    segment_ = 0;
    finished_ = false;
}

PathAim PathFollower::update(LabVec_um p, PathFollowing mode, double threshold_um,
                             double lookahead_um) {
    if (nodes_.empty()) {
        return {p, 0, true, 0.0};
    }
    if (nodes_.size() == 1) {
        finished_ = finished_ || (nodes_.front() - p).norm() < threshold_um;
        return {nodes_.front(), 0, finished_, (nodes_.front() - p).norm()};
    }
    return mode == PathFollowing::NodeByNode ? nodeByNode(p, threshold_um)
                                             : purePursuit(p, threshold_um, lookahead_um);
}

PathAim PathFollower::nodeByNode(LabVec_um p, double threshold_um) {
    const int last = static_cast<int>(nodes_.size()) - 1;
    while (!finished_ && (nodes_[static_cast<std::size_t>(node_)] - p).norm() < threshold_um) {
        if (node_ == last) {
            finished_ = true;
        } else {
            ++node_;
        }
    }
    const auto i = static_cast<std::size_t>(node_);
    const double xt =
        i == 0 ? (nodes_[0] - p).norm() : distanceToSegment_um(nodes_[i - 1], nodes_[i], p);
    return {nodes_[i], node_, finished_, xt};
}

LabVec_um PathFollower::pointAt(double s_um) const {
    if (s_um <= 0.0) {
        return nodes_.front();
    }
    if (s_um >= cumulative_um_.back()) {
        return nodes_.back();
    }
    const auto it = std::upper_bound(cumulative_um_.begin(), cumulative_um_.end(), s_um);
    const auto j = static_cast<std::size_t>(it - cumulative_um_.begin());  // s in [c[j-1], c[j])
    const double len = cumulative_um_[j] - cumulative_um_[j - 1];
    const double t = len > 0.0 ? (s_um - cumulative_um_[j - 1]) / len : 0.0;
    return nodes_[j - 1] + (nodes_[j] - nodes_[j - 1]) * t;
}

PathAim PathFollower::purePursuit(LabVec_um p, double threshold_um, double lookahead_um) {
    // Project onto the segments a little ahead of the current progress only: the progress
    // never jumps to a later part of a path that crosses itself, nor goes back.
    const double total = cumulative_um_.back();
    const double horizon = progress_um_ + 3.0 * lookahead_um + 10.0;
    double best_d2 = std::numeric_limits<double>::infinity();
    double best_s = progress_um_;
    int best_seg = segment_;
    LabVec_um best_point = pointAt(progress_um_);
    for (std::size_t j = static_cast<std::size_t>(segment_); j + 1 < nodes_.size(); ++j) {
        if (cumulative_um_[j] > horizon) {
            break;
        }
        const LabVec_um a = nodes_[j];
        const LabVec_um ab = nodes_[j + 1] - a;
        const double len2 = ab.squaredNorm();
        double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        double s = cumulative_um_[j] + t * std::sqrt(len2);
        if (s < progress_um_) {
            s = progress_um_;
            t = len2 > 0.0 ? (s - cumulative_um_[j]) / std::sqrt(len2) : 0.0;
        }
        const LabVec_um q = a + ab * t;
        const double d2 = (q - p).squaredNorm();
        if (d2 < best_d2) {
            best_d2 = d2;
            best_s = s;
            best_seg = static_cast<int>(j);
            best_point = q;
        }
    }
    progress_um_ = std::max(progress_um_, best_s);
    segment_ = best_seg;
    const double aim_s = std::min(total, progress_um_ + lookahead_um);
    if (!finished_ && aim_s >= total && (nodes_.back() - p).norm() < threshold_um) {
        finished_ = true;
    }
    node_ = std::min(segment_ + 1, static_cast<int>(nodes_.size()) - 1);
    return {pointAt(aim_s), node_, finished_, (best_point - p).norm()};
}

}  // namespace microsteer::control
