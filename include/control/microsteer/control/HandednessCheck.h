#pragma once
// The live check for a camera-to-coil frame of the wrong handedness (a mirrored image that is
// not configured as such). Then turning the field one way turns the robot the other way, every
// heading correction makes the error grow and the robot spirals; no offset estimate can fix
// it. The loop feeds this check, every frame the field is on and the robot tracked, with the
// field's heading and the robot's position (lab frame). Over blocks of `block_s` it takes the
// field's mean heading F and the robot's direction of motion V, and over the last `window`
// blocks it asks which frame explains them, as calibrate-frame does (coils/CameraFrameFit.h)
// with the headings it happens to see:
//
//   the configured frame is right:  V = F - a   (a: what is left of the robot's offset)
//   it has the wrong handedness:    V = c - F   (the robot turns against the field)
//
// Each is measured by the agreement |mean exp(i(F -+ V))| (1: every block fits, about 0.3 for
// unrelated angles). It trips when the mirrored relation fits and the configured one does not.
//
// Margins, so that noise never trips it: a block counts only when the field held still in it
// (steadiness, so a field that swings faster than the robot can turn, as Algorithm 1's does
// while it orbits the target, is not read as anything) and the robot moved far enough for its
// direction to be clear of Brownian noise; the field's headings must be spread over the window
// (on one axis the two relations cannot be told apart); and the agreements have wide margins:
// sixteen unrelated blocks reach 0.8 with a probability of about exp(-16 * 0.8^2) ~ 4e-5, and
// must at the same time fit the configured frame badly. In a mirrored world the mirrored
// agreement is 0.93-0.98 (measured): the check trips 12-21 s after arming.

#include <complex>
#include <deque>
#include <optional>
#include <string>

#include "microsteer/core/Vec2.h"

namespace microsteer::control {

struct HandednessCheckSettings {
    double block_s{0.5};
    double min_block_motion_um{2.5};
    double min_field_steadiness{0.9};  // |mean unit field| within a block (0.9: about +-25 deg)
    int window{16};                    // blocks
    double min_mirrored_agreement{0.8};
    double max_configured_agreement{0.4};
    double max_heading_concentration{0.8};  // |mean exp(2iF)|: the headings must spread
};

class HandednessCheck {
  public:
    explicit HandednessCheck(const HandednessCheckSettings& settings = {});

    // One frame with the field on and the robot found.
    void add(double time_s, double field_heading_lab_rad, LabVec_um robot_um);
    // The field went off, or what it steered changed (a calibration): start afresh.
    void reset();

    bool tripped() const { return tripped_; }
    int blocksInWindow() const { return static_cast<int>(blocks_.size()); }
    // The agreements over the window now (0 before it is full).
    double mirroredAgreement() const { return mirrored_; }
    double configuredAgreement() const { return configured_; }
    // "over the last 16 steady blocks the robot's motion fits a mirrored field (0.97) and not
    // the field itself (0.08)"
    std::string describe() const;

  private:
    struct Block {
        double field_heading_rad{0.0};
        double motion_heading_rad{0.0};
    };
    void closeBlock();
    void evaluate();

    HandednessCheckSettings settings_;
    // The block being filled.
    std::optional<double> start_s_;
    std::complex<double> field_sum_{};
    int field_samples_{0};
    LabVec_um first_um_{};
    LabVec_um last_um_{};
    std::deque<Block> blocks_;  // the informative ones, newest last
    double mirrored_{0.0};
    double configured_{0.0};
    bool tripped_{false};
};

}  // namespace microsteer::control
