#pragma once
// Mean velocity over the last N positions (the paper's estimate), or over a window in
// seconds, with an estimate of its own noise so the heading's signal-to-noise is known.

#include <cstddef>

#include "microsteer/control/ControllerSettings.h"
#include "microsteer/control/RingBuffer.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::control {

struct VelocityEstimate {
    bool valid{false};
    LabVec_um velocity_um_s{};
    // Standard deviation of each velocity component of the mean, from the scatter of the
    // per-frame steps: with independent steps sigma_mean = sigma_step / sqrt(n-1); with the
    // covariance model the position error's share, which cancels in the mean, is removed.
    double noise_um_s{0.0};
    // |v| / noise: heading noise is about 1/snr rad.
    double heading_snr{0.0};
    int samples{0};
    double start_time_s{0.0};
    double end_time_s{0.0};
};

class VelocityEstimator {
  public:
    explicit VelocityEstimator(std::size_t capacity = 128);

    // Covariance needs this many steps in a window; shorter ones use independent steps.
    static constexpr int kMinCovarianceSteps = 8;
    void setNoiseModel(VelocityNoiseModel model) { noise_model_ = model; }

    void reset() { history_.clear(); }
    void push(double time_s, LabVec_um position_um);
    std::size_t size() const { return history_.size(); }
    std::size_t capacity() const { return history_.capacity(); }
    bool empty() const { return history_.empty(); }
    LabVec_um latestPosition_um() const { return history_.back().position_um; }
    double latestTime_s() const { return history_.back().time_s; }

    // Mean velocity (last - first) / (t_last - t_first) over the newest n positions.
    VelocityEstimate lastN(int n) const;
    // The same over n positions ending skip_newest positions before the newest one.
    VelocityEstimate lastNBefore(int n, int skip_newest) const;
    // Over the positions no older than window_s before the newest one.
    VelocityEstimate window(double window_s) const;
    // How many positions that is (1 with a single position, 0 when empty).
    int positionsWithin(double window_s) const;
    // The smallest n in [n_min, n_max] whose heading SNR reaches target_snr (n_max if none).
    // Above 64 positions n is tried in steps of n/32 (3 %), so a fast camera's long window
    // costs tens of estimates a frame, not hundreds.
    VelocityEstimate adaptive(double target_snr, int n_min, int n_max) const;

  private:
    struct Sample {
        double time_s{0.0};
        LabVec_um position_um{};
    };
    // Per-component variance of the mean velocity over the steps from `oldest` (fromBack
    // index) to the newest `newest`, given that mean.
    double meanVariance(std::size_t oldest, std::size_t newest, LabVec_um mean_um_s) const;

    RingBuffer<Sample> history_;
    VelocityNoiseModel noise_model_{VelocityNoiseModel::IndependentSteps};
};

}  // namespace microsteer::control
