#pragma once
// Stable identities for every particle in view: the trackpy link(search_range, memory)
// equivalent, with a constant-velocity prediction.
//
// Each frame, every live track predicts its position; track–detection pairs closer than the
// search range are candidate links; the pairs are split into independent clusters and each
// cluster is solved exactly (Hungarian algorithm on squared distances, with "no link" costing
// search_range²), so the assignment is globally consistent. Unmatched detections start new
// tracks; unmatched tracks are remembered for `memory` frames.

#include <span>
#include <utility>
#include <vector>

#include "microsteer/core/Vec2.h"
#include "microsteer/vision/Detection.h"

namespace microsteer::vision {

struct Track {
    int id{0};
    // Last measured position (tracks in memory keep the position where they were last seen).
    PixelVec position_px{};
    PixelVec velocity_px_s{};
    // 0 when matched in the last frame.
    int missed_frames{0};
    Detection last{};
};

struct MultiObjectTrackerSettings {
    double search_range_px{5.0};
    // Frames a track may go unmatched before it is dropped (trackpy's memory).
    int memory_frames{3};
    // Use the constant-velocity prediction. Off for diffusing particles (their velocity is
    // noise, as trackpy assumes); on for swimmers and driven robots.
    bool predict_velocity{true};
    // Velocity smoothing: v ← v + alpha·(v_measured − v).
    double velocity_alpha{0.5};
};

class MultiObjectTracker {
  public:
    explicit MultiObjectTracker(MultiObjectTrackerSettings settings = {});

    void update(std::span<const Detection> detections, double time_s);
    // Live tracks, including those in memory (missed_frames > 0).
    std::span<const Track> tracks() const { return tracks_; }
    // For each detection of the last update, the id of the track it belongs to.
    std::span<const int> detectionIds() const { return detection_ids_; }
    void reset();
    // Sizes the work buffers for frames of width_px × height_px with up to `detections` a
    // frame, so that update() allocates nothing while a crowd spreads over the frame (the
    // search grid covers the detections' extent, which grows as particles move apart).
    void reserveFor(int width_px, int height_px, std::size_t detections);

    const MultiObjectTrackerSettings& settings() const { return settings_; }

  private:
    // The steps of update(): predicted positions, candidate links within the search range,
    // the exact assignment per independent cluster, then the tracks moved, aged or started.
    void predict(double time_s);
    void findCandidateLinks(std::span<const Detection> detections);
    void solveClusters(std::span<const Detection> detections);
    void applyLinks(std::span<const Detection> detections, double time_s);
    // One cluster: exactly (Hungarian) or, above kMaxExactCluster members, greedily.
    void solveCluster(std::span<const int> track_indices, std::span<const int> det_indices,
                      std::span<const Detection> detections);
    void linkGreedily(std::span<const int> track_indices, std::span<const int> det_indices,
                      std::span<const Detection> detections);
    void linkExactly(std::span<const int> track_indices, std::span<const int> det_indices,
                     std::span<const Detection> detections);
    // The assignment minimising cost_ (an (n+1)² matrix, 1-indexed) into p_.
    void solveAssignment(std::size_t n);
    // Squared distance from the track's prediction, or kForbidden beyond the search range.
    double linkCost(int track, int detection, std::span<const Detection> detections) const;
    void link(int track, int detection);

    struct GreedyLink {
        double cost;
        int row;
        int col;
    };

    MultiObjectTrackerSettings settings_;
    std::vector<Track> tracks_;
    std::vector<double> track_time_s_;  // when each track was last matched
    std::vector<PixelVec> predicted_;
    std::vector<int> detection_ids_;
    std::vector<int> det_to_track_;  // index into tracks_, -1 = none
    std::vector<int> track_to_det_;
    int next_id_{0};
    bool have_time_{false};
    double last_time_s_{0.0};

    // Work buffers.
    std::vector<int> grid_heads_;
    std::vector<int> grid_next_;
    std::vector<int> parent_;
    std::vector<std::pair<int, int>> pairs_;
    std::vector<int> cluster_tracks_;
    std::vector<int> cluster_dets_;
    std::vector<double> cost_;
    std::vector<double> u_, v_;
    std::vector<int> p_, way_;
    std::vector<double> minv_;
    std::vector<char> used_;
    std::vector<Track> next_tracks_;
    std::vector<double> next_time_s_;
    std::vector<std::pair<int, int>> members_;  // (cluster root, node)
    std::vector<GreedyLink> greedy_;
};

}  // namespace microsteer::vision
