#pragma once
// How the adaptive controller learns an induced (axial) offset before it trusts it.
//
// A sample s = angle(B) - angle(v) is the offset only if the robot has settled under B. Under
// an induced moment (torque ~ sin 2 delta) a robot that starts near a quarter turn from the
// field barely turns for a second: its heading is steady and the sample is off by up to
// 90 deg. And while the field is turned with the robot (the turn limit), it leads the heading
// by construction, so s says nothing about the robot. So until the estimate is identified the
// field moves in steps of at least min_step (at most the turn limit), each held until a
// sample has come in; the estimate is identified when the first samples after two steps
// agree modulo 180 deg: a robot that follows a field step of less than 90 deg is settled
// on a stable branch. A sample that disagrees with the one before restarts the estimate
// from it (the later sample followed a step; the earlier may not have). docs/control.md,
// "Induced moments".

#include "microsteer/core/Vec2.h"

namespace microsteer::control {

enum class ProbeVerdict { First, Agrees, Disagrees };

class AxialIdentification {
  public:
    struct Limits {
        double min_step_rad{0.0};
        double max_step_rad{0.0};
        double agreement_rad{0.0};
        // A judged sample's velocity window starts this long after its step.
        double settle_s{0.0};
    };
    explicit AxialIdentification(Limits limits);

    void reset();
    void setLimits(Limits limits) { limits_ = limits; }

    bool identified() const { return identified_; }
    // A field is held (the first switch-on sets it).
    bool holding() const { return has_field_; }
    Vec2 heldField() const { return field_; }
    void hold(Vec2 field, double time_s);

    // Only the first sample under each held field whose window starts settle_s after the
    // step is judged; false for the others.
    bool judges(double window_start_s) const {
        return has_field_ && !sampled_ && window_start_s >= held_since_s_ + limits_.settle_s;
    }
    // The first sample (s = angle(held field) - angle(v)) under the held field.
    ProbeVerdict judge(double sample_rad);
    // A sample is in: the next field may be set.
    bool readyToStep() const { return sampled_; }
    // The next field to hold: toward `wanted`, by at least min_step (a smaller step proves
    // nothing) and at most max_step from the held field (the robot follows a step of less
    // than 90 deg the same way round, whatever the offset is), always the same way round
    // while more than 90 deg remain.
    Vec2 step(Vec2 wanted, double time_s);

  private:
    Limits limits_;
    double held_since_s_{0.0};
    int side_{0};
    bool identified_{false};
    bool has_field_{false};
    Vec2 field_{};
    bool sampled_{false};
    bool has_previous_{false};
    Vec2 previous_field_{};
    double previous_sample_rad_{0.0};
};

}  // namespace microsteer::control
