#include "microsteer/vision/MultiObjectTracker.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace microsteer::vision {

namespace {

// Cost of a link that is not allowed; finite so that the Hungarian arithmetic stays exact.
constexpr double kForbidden = 1e12;
// Above this many members a cluster is linked greedily by distance: the exact solver is
// cubic, and clusters that large only occur when the search range is far too big.
constexpr std::size_t kMaxExactCluster = 400;

int findRoot(std::vector<int>& parent, int i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
        parent[static_cast<std::size_t>(i)] =
            parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
        i = parent[static_cast<std::size_t>(i)];
    }
    return i;
}

}  // namespace

MultiObjectTracker::MultiObjectTracker(MultiObjectTrackerSettings settings) : settings_(settings) {}

void MultiObjectTracker::reset() {
    tracks_.clear();
    track_time_s_.clear();
    detection_ids_.clear();
    next_id_ = 0;
}

void MultiObjectTracker::reserveFor(int width_px, int height_px, std::size_t detections) {
    // The grid findCandidateLinks() lays over the detections' extent, at its widest.
    const double cell = std::max(settings_.search_range_px, 1e-6);
    const auto cells = [&](int extent_px) {
        return static_cast<std::size_t>(std::min(4096, static_cast<int>(extent_px / cell) + 1));
    };
    grid_heads_.reserve(cells(width_px) * cells(height_px));
    for (auto* v : {&grid_next_, &detection_ids_, &det_to_track_, &track_to_det_, &parent_,
                    &cluster_tracks_, &cluster_dets_})
        v->reserve(2 * detections);
    tracks_.reserve(2 * detections);
    next_tracks_.reserve(2 * detections);
    track_time_s_.reserve(2 * detections);
    next_time_s_.reserve(2 * detections);
    predicted_.reserve(2 * detections);
    pairs_.reserve(8 * detections);
    members_.reserve(4 * detections);
}

void MultiObjectTracker::update(std::span<const Detection> detections, double time_s) {
    predict(time_s);
    findCandidateLinks(detections);
    solveClusters(detections);
    applyLinks(detections, time_s);
}

void MultiObjectTracker::predict(double time_s) {
    const std::size_t nt = tracks_.size();
    predicted_.resize(nt);
    for (std::size_t i = 0; i < nt; ++i) {
        const double dt = time_s - track_time_s_[i];
        predicted_[i] = settings_.predict_velocity
                            ? tracks_[i].position_px + tracks_[i].velocity_px_s * dt
                            : tracks_[i].position_px;
    }
}

void MultiObjectTracker::findCandidateLinks(std::span<const Detection> detections) {
    // Track–detection pairs within the search range, through a grid of search-range cells.
    const std::size_t nt = tracks_.size();
    const std::size_t nd = detections.size();
    const double range = settings_.search_range_px;
    const double range2 = range * range;
    pairs_.clear();
    if (nt == 0 || nd == 0)
        return;
    double min_x = detections[0].position_px.x, min_y = detections[0].position_px.y;
    double max_x = min_x, max_y = min_y;
    for (const Detection& d : detections) {
        min_x = std::min(min_x, d.position_px.x);
        min_y = std::min(min_y, d.position_px.y);
        max_x = std::max(max_x, d.position_px.x);
        max_y = std::max(max_y, d.position_px.y);
    }
    const double cell = std::max(range, 1e-6);
    const int gx = std::min(4096, static_cast<int>((max_x - min_x) / cell) + 1);
    const int gy = std::min(4096, static_cast<int>((max_y - min_y) / cell) + 1);
    const auto cellOf = [&](double v, double lo, int n) {
        return std::clamp(static_cast<int>((v - lo) / cell), 0, n - 1);
    };
    grid_heads_.assign(static_cast<std::size_t>(gx) * static_cast<std::size_t>(gy), -1);
    grid_next_.assign(nd, -1);
    for (std::size_t j = 0; j < nd; ++j) {
        const int c = cellOf(detections[j].position_px.y, min_y, gy) * gx +
                      cellOf(detections[j].position_px.x, min_x, gx);
        grid_next_[j] = grid_heads_[static_cast<std::size_t>(c)];
        grid_heads_[static_cast<std::size_t>(c)] = static_cast<int>(j);
    }
    for (std::size_t i = 0; i < nt; ++i) {
        const PixelVec p = predicted_[i];
        if (p.x < min_x - range || p.x > max_x + range || p.y < min_y - range ||
            p.y > max_y + range) {
            continue;
        }
        const int cx = static_cast<int>(std::floor((p.x - min_x) / cell));
        const int cy = static_cast<int>(std::floor((p.y - min_y) / cell));
        for (int yy = std::max(0, cy - 1); yy <= std::min(gy - 1, cy + 1); ++yy) {
            for (int xx = std::max(0, cx - 1); xx <= std::min(gx - 1, cx + 1); ++xx) {
                for (int j = grid_heads_[static_cast<std::size_t>(yy * gx + xx)]; j >= 0;
                     j = grid_next_[static_cast<std::size_t>(j)]) {
                    if ((detections[static_cast<std::size_t>(j)].position_px - p).squaredNorm() <=
                        range2) {
                        pairs_.emplace_back(static_cast<int>(i), j);
                    }
                }
            }
        }
    }
}

void MultiObjectTracker::solveClusters(std::span<const Detection> detections) {
    // Independent clusters (tracks 0..nt-1, detections nt..nt+nd-1), each solved exactly.
    const std::size_t nt = tracks_.size();
    const std::size_t nd = detections.size();
    parent_.resize(nt + nd);
    std::iota(parent_.begin(), parent_.end(), 0);
    for (const auto& [i, j] : pairs_) {
        const int a = findRoot(parent_, i);
        const int b = findRoot(parent_, static_cast<int>(nt) + j);
        if (a != b)
            parent_[static_cast<std::size_t>(a)] = b;
    }
    track_to_det_.assign(nt, -1);
    det_to_track_.assign(nd, -1);
    // Order the linked nodes by cluster root so that each cluster is contiguous.
    members_.clear();
    for (std::size_t n = 0; n < nt + nd; ++n) {
        const int root = findRoot(parent_, static_cast<int>(n));
        members_.emplace_back(root, static_cast<int>(n));
    }
    std::sort(members_.begin(), members_.end());
    for (std::size_t s = 0; s < members_.size();) {
        std::size_t e = s;
        cluster_tracks_.clear();
        cluster_dets_.clear();
        while (e < members_.size() && members_[e].first == members_[s].first) {
            const int node = members_[e].second;
            if (node < static_cast<int>(nt)) {
                cluster_tracks_.push_back(node);
            } else {
                cluster_dets_.push_back(node - static_cast<int>(nt));
            }
            ++e;
        }
        if (!cluster_tracks_.empty() && !cluster_dets_.empty()) {
            solveCluster(cluster_tracks_, cluster_dets_, detections);
        }
        s = e;
    }
}

void MultiObjectTracker::applyLinks(std::span<const Detection> detections, double time_s) {
    // Matched tracks move, unmatched ones age, unmatched detections start tracks.
    const std::size_t nt = tracks_.size();
    const std::size_t nd = detections.size();
    next_tracks_.clear();
    next_time_s_.clear();
    detection_ids_.assign(nd, -1);
    for (std::size_t i = 0; i < nt; ++i) {
        Track t = tracks_[i];
        const int j = track_to_det_[i];
        if (j >= 0) {
            const Detection& d = detections[static_cast<std::size_t>(j)];
            const double dt = time_s - track_time_s_[i];
            if (dt > 0.0) {
                const PixelVec measured = (d.position_px - t.position_px) / dt;
                t.velocity_px_s =
                    t.velocity_px_s + (measured - t.velocity_px_s) * settings_.velocity_alpha;
            }
            t.position_px = d.position_px;
            t.last = d;
            t.missed_frames = 0;
            detection_ids_[static_cast<std::size_t>(j)] = t.id;
            next_tracks_.push_back(t);
            next_time_s_.push_back(time_s);
        } else if (t.missed_frames < settings_.memory_frames) {
            ++t.missed_frames;
            next_tracks_.push_back(t);
            next_time_s_.push_back(track_time_s_[i]);
        }
    }
    for (std::size_t j = 0; j < nd; ++j) {
        if (detection_ids_[j] >= 0)
            continue;
        Track t;
        t.id = next_id_++;
        t.position_px = detections[j].position_px;
        t.last = detections[j];
        detection_ids_[j] = t.id;
        next_tracks_.push_back(t);
        next_time_s_.push_back(time_s);
    }
    tracks_.swap(next_tracks_);
    track_time_s_.swap(next_time_s_);
}

double MultiObjectTracker::linkCost(int track, int detection,
                                    std::span<const Detection> detections) const {
    const double range2 = settings_.search_range_px * settings_.search_range_px;
    const double d2 = (detections[static_cast<std::size_t>(detection)].position_px -
                       predicted_[static_cast<std::size_t>(track)])
                          .squaredNorm();
    return d2 <= range2 ? d2 : kForbidden;
}

void MultiObjectTracker::link(int track, int detection) {
    track_to_det_[static_cast<std::size_t>(track)] = detection;
    det_to_track_[static_cast<std::size_t>(detection)] = track;
}

void MultiObjectTracker::solveCluster(std::span<const int> track_indices,
                                      std::span<const int> det_indices,
                                      std::span<const Detection> detections) {
    if (track_indices.size() == 1 && det_indices.size() == 1) {
        if (linkCost(track_indices[0], det_indices[0], detections) < kForbidden)
            link(track_indices[0], det_indices[0]);
        return;
    }
    if (track_indices.size() + det_indices.size() > kMaxExactCluster) {
        linkGreedily(track_indices, det_indices, detections);
        return;
    }
    linkExactly(track_indices, det_indices, detections);
}

void MultiObjectTracker::linkGreedily(std::span<const int> track_indices,
                                      std::span<const int> det_indices,
                                      std::span<const Detection> detections) {
    greedy_.clear();
    for (std::size_t r = 0; r < track_indices.size(); ++r) {
        for (std::size_t c = 0; c < det_indices.size(); ++c) {
            const double cost = linkCost(track_indices[r], det_indices[c], detections);
            if (cost < kForbidden)
                greedy_.push_back({cost, static_cast<int>(r), static_cast<int>(c)});
        }
    }
    std::sort(greedy_.begin(), greedy_.end(),
              [](const GreedyLink& x, const GreedyLink& y) { return x.cost < y.cost; });
    for (const GreedyLink& g : greedy_) {
        const int ti = track_indices[static_cast<std::size_t>(g.row)];
        const int dj = det_indices[static_cast<std::size_t>(g.col)];
        if (track_to_det_[static_cast<std::size_t>(ti)] >= 0 ||
            det_to_track_[static_cast<std::size_t>(dj)] >= 0) {
            continue;
        }
        link(ti, dj);
    }
}

void MultiObjectTracker::linkExactly(std::span<const int> track_indices,
                                     std::span<const int> det_indices,
                                     std::span<const Detection> detections) {
    // Square problem of size a+b: [links | track unmatched; detection unmatched | 0], where
    // leaving a track or a detection unmatched costs search_range² each (as in trackpy).
    const std::size_t a = track_indices.size();
    const std::size_t b = det_indices.size();
    const double range2 = settings_.search_range_px * settings_.search_range_px;
    const std::size_t n = a + b;
    cost_.assign((n + 1) * (n + 1), 0.0);
    const auto C = [&](std::size_t r, std::size_t c) -> double& { return cost_[r * (n + 1) + c]; };
    for (std::size_t r = 0; r < n; ++r) {
        for (std::size_t c = 0; c < n; ++c) {
            double v = 0.0;
            if (r < a && c < b) {
                v = linkCost(track_indices[r], det_indices[c], detections);
            } else if (r < a) {
                v = (c - b == r) ? range2 : kForbidden;
            } else if (c < b) {
                v = (r - a == c) ? range2 : kForbidden;
            }
            C(r + 1, c + 1) = v;
        }
    }
    solveAssignment(n);
    for (std::size_t c = 1; c <= b; ++c) {
        const auto r = static_cast<std::size_t>(p_[c]);
        if (r == 0 || r > a)
            continue;
        if (C(r, c) >= kForbidden)
            continue;
        link(track_indices[r - 1], det_indices[c - 1]);
    }
}

void MultiObjectTracker::solveAssignment(std::size_t n) {
    // Hungarian algorithm with potentials on cost_ ((n+1)², 1-indexed rows and columns):
    // p_[column] is the row assigned to it.
    const auto C = [&](std::size_t r, std::size_t c) { return cost_[r * (n + 1) + c]; };
    u_.assign(n + 1, 0.0);
    v_.assign(n + 1, 0.0);
    p_.assign(n + 1, 0);
    way_.assign(n + 1, 0);
    for (std::size_t i = 1; i <= n; ++i) {
        p_[0] = static_cast<int>(i);
        std::size_t j0 = 0;
        minv_.assign(n + 1, 1e300);
        used_.assign(n + 1, 0);
        do {
            used_[j0] = 1;
            const auto i0 = static_cast<std::size_t>(p_[j0]);
            double delta = 1e300;
            std::size_t j1 = 0;
            for (std::size_t j = 1; j <= n; ++j) {
                if (used_[j])
                    continue;
                const double cur = C(i0, j) - u_[i0] - v_[j];
                if (cur < minv_[j]) {
                    minv_[j] = cur;
                    way_[j] = static_cast<int>(j0);
                }
                if (minv_[j] < delta) {
                    delta = minv_[j];
                    j1 = j;
                }
            }
            for (std::size_t j = 0; j <= n; ++j) {
                if (used_[j]) {
                    u_[static_cast<std::size_t>(p_[j])] += delta;
                    v_[j] -= delta;
                } else {
                    minv_[j] -= delta;
                }
            }
            j0 = j1;
        } while (p_[j0] != 0);
        do {
            const auto j1 = static_cast<std::size_t>(way_[j0]);
            p_[j0] = p_[j1];
            j0 = j1;
        } while (j0 != 0);
    }
}

}  // namespace microsteer::vision
