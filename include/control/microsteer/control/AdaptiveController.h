#pragma once
// The adaptive steering law: every frame, the velocity over an N chosen from the heading's
// SNR feeds the continuous offset estimate; the field is aimed at the desired heading
// (from the position predicted at actuation time toward the aim point) plus the offset.

#include "microsteer/control/AxialIdentification.h"
#include "microsteer/control/ControllerSettings.h"
#include "microsteer/control/OffsetEstimator.h"
#include "microsteer/control/VelocityEstimator.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::control {

class AdaptiveController {
  public:
    explicit AdaptiveController(const ControllerSettings& s);

    void reset();
    void setSettings(const ControllerSettings& s);

    // Feed one valid position (call first in a frame); learn_offset=false keeps the offset
    // estimate as it is (e.g. while holding).
    void observe(double time_s, LabVec_um position_um, bool learn_offset = true);
    // The robot's position expected when the next field takes effect.
    LabVec_um predictedPosition_um() const;
    // Field direction (unit) that makes the robot move from the predicted position toward
    // aim_um. Before the first estimate the field stays where it was first switched on
    // (toward the aim, offset taken as 0): chasing the aim would keep the field moving and
    // every move restarts the settle time, delaying the estimate. With axial_offset a turn
    // bigger than axial_max_turn_rad is asked for in steps, always the same way round until
    // less than 90 deg remain (an aim straight behind would otherwise flip the side every
    // frame on the velocity's noise, and the robot would swim straight on).
    Vec2 fieldDirectionToward(LabVec_um aim_um);
    // Record the field actually applied from time_s on (call last in a frame).
    void noteField(double time_s, Vec2 direction, bool on);
    // The field recorded by the last noteField was in fact this one.
    void correctLastField(Vec2 direction, bool on) { offset_.correctLastField(direction, on); }
    // The track was lost: drop the velocity history (the offset estimate is kept).
    void trackLost(double time_s);

    const VelocityEstimate& velocity() const { return velocity_; }
    const OffsetEstimator& offset() const { return offset_; }

  private:
    bool headingSteady() const;
    void learnFromVelocity();
    LabVec_um limitTurn(LabVec_um heading);
    Vec2 steadyLaw(LabVec_um aim_direction);
    Vec2 identifyingField(LabVec_um aim_direction);

    ControllerSettings s_;
    VelocityEstimator positions_;
    OffsetEstimator offset_;
    VelocityEstimate velocity_{};
    bool has_initial_field_{false};
    Vec2 initial_field_{};
    double last_time_s_{0.0};
    // The last observe() learnt the offset (not while holding, where the robot orbits and
    // every turn is limited by design).
    bool learning_{true};
    // axial_offset: the held steps before the offset is identified.
    AxialIdentification identification_;
    // The last field asked for a limited turn (axial), and which way (+1 CCW, -1 CW, 0 none).
    bool turn_limited_{false};
    int turn_sign_{0};
    double turn_limited_since_s_{0.0};
    Vec2 last_field_{};
    // Velocity windows must start at or after this to be learnt from: a turn-limited field
    // leads the heading by design (up to axial_max_turn_rad), and a sample taken while the
    // robot chases it is biased by that lead; learnt, the bias turns the next field further
    // and the estimate runs away.
    double turn_settled_from_s_{-1e300};
};

}  // namespace microsteer::control
