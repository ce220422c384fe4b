#pragma once
// Continuous estimate of the magnetic offset alpha (moment angle relative to heading): the
// speed-weighted circular mean of angle(B) - angle(v) over a sliding time window, using
// only samples whose velocity window started after the field had settled, with outlier
// rejection and a confidence value. A drifting alpha is followed with a lag of about half
// the window.

#include <cstddef>

#include "microsteer/control/RingBuffer.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::control {

struct OffsetEstimatorSettings {
    double window_s{4.0};
    // Minimum settle time after a field change (and after switching on).
    double settle_s{0.2};
    // Time the robot needs to follow a 90 deg turn of the field (0.5 s at 1 mT for
    // k = 6 rad/(s mT)). A turn by D needs this x ln(tan(D/2)/tan(2.5 deg)) / ln(1/tan(2.5
    // deg)) to come within 5 deg: a 180 deg reversal (which starts with no torque at all)
    // about twice as long as 90 deg, a 20 deg turn less than half.
    double alignment_90deg_s{0.5};
    double field_change_threshold_rad{0.35};
    double outlier_threshold_rad{0.87};
    double min_speed_um_s{2.0};
    double min_sample_snr{3.0};
    // Samples (frames) for the confidence to reach 1 - 1/e of the resultant length.
    double confidence_samples{8.0};
    // Consecutive rejected samples after which the estimate is thrown away: alpha jumped,
    // or the estimate was wrong.
    int max_consecutive_outliers{30};
    std::size_t capacity{512};
    // Axial: the offset is known only modulo 180 deg (an induced moment: a field and its
    // reverse give the same heading). Samples are averaged as axes (doubled angles) and the
    // estimate lies in (-90, 90] deg.
    bool axial{false};
};

class OffsetEstimator {
  public:
    explicit OffsetEstimator(OffsetEstimatorSettings s = {});

    void reset();
    void setSettings(const OffsetEstimatorSettings& s);

    // The field in force from time_s on (call once per frame, after the sample of that
    // frame). field_on=false counts as a change: the robot wanders while the field is off.
    void noteField(double time_s, Vec2 field_direction, bool field_on);

    // The field of the newest noteField() was in fact this one (e.g. after a slew limiter).
    void correctLastField(Vec2 field_direction, bool field_on);

    // Forget the samples (and the estimate) but not the fields: the evidence so far was wrong.
    void forgetSamples();

    // One velocity measurement over [start_time_s, end_time_s]. Returns whether it was used.
    bool addSample(double start_time_s, double end_time_s, LabVec_um velocity_um_s,
                   double heading_snr);

    bool hasEstimate() const { return has_estimate_; }
    double estimate_rad() const { return estimate_rad_; }
    double confidence() const { return confidence_; }
    // Time of the last big field change (or field off).
    double lastFieldChange_s() const { return last_change_s_; }
    // Velocity windows must start at or after this time to be used.
    double settledFrom_s() const { return settled_from_s_; }
    // The settle time for a field turn of turn_rad (>= settle_s).
    double settleFor_s(double turn_rad) const;

  private:
    struct FieldRecord {
        double time_s{0.0};
        Vec2 direction{};
        bool on{false};
    };
    struct Sample {
        double time_s{0.0};
        double angle_rad{0.0};
        double weight{0.0};
    };
    void recompute(double now_s);
    // a - b as offsets: wrapped to (-180, 180] deg, or to (-90, 90] deg when axial.
    double angularDistance(double a_rad, double b_rad) const;
    bool meanFieldDirection(double from_s, double to_s, Vec2& out) const;

    OffsetEstimatorSettings s_;
    RingBuffer<FieldRecord> fields_;
    RingBuffer<Sample> samples_;
    bool have_reference_{false};
    Vec2 reference_direction_{};
    // The direction the robot had settled to before the current run of changes: a
    // reversal made of several 20-40 deg steps is timed as the whole reversal.
    Vec2 anchor_direction_{};
    double last_change_s_{-1e300};
    double settled_from_s_{-1e300};
    bool has_estimate_{false};
    double estimate_rad_{0.0};
    double confidence_{0.0};
    int consecutive_outliers_{0};
};

}  // namespace microsteer::control
