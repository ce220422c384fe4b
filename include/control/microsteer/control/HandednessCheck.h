#pragma once
// The live check for a camera-to-coil frame of the wrong handedness (a mirrored image that is
// not configured as such). Then turning the field one way turns the robot the other way, every
// heading correction makes the error grow and the robot spirals; no offset estimate can fix
// it. This check watches for exactly that sign: the loop feeds it, every frame the field is on
// and the robot tracked, the field's heading and the robot's position (lab frame). Over
// blocks of `block_s` it takes the field's mean heading and the robot's direction of motion;
// between two blocks in which the field turned by a clear angle (and the robot moved far
// enough for its direction to be clear of Brownian noise) it compares the robot's turn with
// the field's. Wrong handedness: the robot turned against the field in `against_to_trip` of
// the last `window` such comparisons.
//
// Margins, so that noise never trips it: a turn counts only from min_turn_deg (20 deg; the
// block direction's noise at 8 um/s over 0.5 s is a few degrees), turns near 180 deg (whose
// sense is ambiguous) not at all, and most of a window must agree.

#include <deque>
#include <optional>
#include <string>

#include "microsteer/core/Vec2.h"

namespace microsteer::control {

struct HandednessCheckSettings {
    double block_s{0.5};
    double min_turn_deg{20.0};
    double max_turn_deg{160.0};
    double min_block_motion_um{2.5};
    int window{6};
    int against_to_trip{5};
};

class HandednessCheck {
  public:
    explicit HandednessCheck(const HandednessCheckSettings& settings = {});

    // One frame with the field on and the robot found.
    void add(double time_s, double field_heading_lab_rad, LabVec_um robot_um);
    // The field went off, or what it steered changed (a calibration): start afresh.
    void reset();

    bool tripped() const { return tripped_; }
    int againstInWindow() const;
    int comparisonsInWindow() const { return static_cast<int>(votes_.size()); }
    // "5 of the last 6 clear turns of the field" (those the robot turned against)
    std::string describe() const;

  private:
    struct Block {
        double field_heading_rad{0.0};
        double motion_heading_rad{0.0};
        bool moved_enough{false};
    };
    void closeBlock();

    HandednessCheckSettings settings_;
    // The block being filled.
    std::optional<double> start_s_;
    double sum_cos_{0.0};
    double sum_sin_{0.0};
    LabVec_um first_um_{};
    LabVec_um last_um_{};
    std::optional<Block> previous_;
    std::deque<bool> votes_;  // true: the robot turned against the field
    bool tripped_{false};
};

}  // namespace microsteer::control
