#pragma once
// The offset measured from the Janus cap, fused over the frames of one track.
//
// The detector gives the cap's direction per frame (vision::Detection::cap_direction); the
// swimmer moves away from its cap, so the heading is known in that frame without differencing
// positions, and each frame under a settled field gives an offset sample
// s = angle(field) - angle(heading from the cap). One frame's direction is noisy (6 deg median
// error with a strong cap, no direction at all on many frames of a faint one), so the samples
// are fused: their circular mean (of doubled angles when the offset is an axis), with the
// Rayleigh test of the accumulated resultant as the confidence. docs/tracking.md, "Cap
// direction and its confidence"; docs/control.md.

#include <cstddef>

#include "microsteer/control/RingBuffer.h"

namespace microsteer::control {

// The probability that n directions drawn uniformly over the circle have a mean resultant
// length of at least mean_resultant_length (the Rayleigh test of uniformity; Greenwood and
// Durand's approximation, Zar, Biostatistical Analysis, eq. 27.4:
// p = exp(sqrt(1 + 4n + 4(n^2 - R^2)) - (1 + 2n)), R = n * mean resultant length; within
// 0.01 of the exact value for n >= 5, and e^(-n R^2) for large n). 1 for n = 0.
double rayleighUniformProbability(int n, double mean_resultant_length);

struct CapOffsetFusionSettings {
    // Samples older than this (before the newest) are forgotten: the offset may drift.
    double window_s{4.0};
    // An induced moment: the offset is an axis (alpha and alpha + 180 deg are the same).
    bool axial{false};
    std::size_t capacity{512};
};

class CapOffsetFusion {
  public:
    explicit CapOffsetFusion(CapOffsetFusionSettings s = {});

    void reset();
    // One frame's offset sample (angle of the field minus angle of the heading from the cap).
    void addSample(double time_s, double sample_rad);

    int samples() const { return n_; }
    // The circular mean of the samples in the window (axial: in (-90, 90] deg).
    double estimate_rad() const { return estimate_rad_; }
    // Their mean resultant length, 0 (no preferred direction) .. 1 (all equal).
    double resultantLength() const { return resultant_; }
    // 1 - the Rayleigh probability that samples without a preferred offset agree this well:
    // grows with the number of agreeing samples, stays low for scattered ones.
    double confidence() const;

  private:
    struct Sample {
        double time_s{0.0};
        double angle_rad{0.0};
    };
    void recompute(double now_s);

    CapOffsetFusionSettings s_;
    RingBuffer<Sample> samples_;
    int n_{0};
    double estimate_rad_{0.0};
    double resultant_{0.0};
};

}  // namespace microsteer::control
