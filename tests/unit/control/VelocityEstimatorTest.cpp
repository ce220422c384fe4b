#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "microsteer/control/VelocityEstimator.h"

namespace microsteer::control {
namespace {

TEST(VelocityEstimator, MeanVelocityOfAKnownLineIsExact) {
    VelocityEstimator est(64);
    for (int k = 0; k < 40; ++k) {
        const double t = 10.0 + k / 30.0;
        est.push(t, {1.0 + 3.0 * (t - 10.0), 2.0 - 4.0 * (t - 10.0)});
    }
    const VelocityEstimate e = est.lastN(10);
    ASSERT_TRUE(e.valid);
    EXPECT_EQ(e.samples, 10);
    EXPECT_NEAR(e.velocity_um_s.x, 3.0, 1e-9);
    EXPECT_NEAR(e.velocity_um_s.y, -4.0, 1e-9);
    EXPECT_NEAR(e.end_time_s - e.start_time_s, 9.0 / 30.0, 1e-12);
    EXPECT_LT(e.noise_um_s, 1e-6) << "a perfect line has no scatter";
    EXPECT_GT(e.heading_snr, 1e3);
}

TEST(VelocityEstimator, WindowInSecondsDoesNotDependOnTheFrameRate) {
    for (const double fps : {15.0, 30.0, 60.0}) {
        VelocityEstimator est(256);
        for (int k = 0; k < 100; ++k) {
            est.push(k / fps, {5.0 * k / fps, 0.0});
        }
        const VelocityEstimate e = est.window(0.4);
        ASSERT_TRUE(e.valid);
        EXPECT_NEAR(e.end_time_s - e.start_time_s, 0.4, 1e-9) << fps;
        EXPECT_EQ(e.samples, static_cast<int>(std::lround(0.4 * fps)) + 1);
        EXPECT_NEAR(e.velocity_um_s.x, 5.0, 1e-9);
    }
}

TEST(VelocityEstimator, NoiseEstimateMatchesTheScatterOfBrownianEstimates) {
    // Drift 8 µm/s along x plus Brownian motion D = 0.09 µm^2/s at 30 fps; over N = 10
    // positions (T = 0.3 s) each component's error is sqrt(2 D / T) = 0.775 µm/s.
    constexpr double kD = 0.09;
    constexpr double kDt = 1.0 / 30.0;
    constexpr int kN = 10;
    std::mt19937 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    VelocityEstimator est(32);
    LabVec_um p{};
    std::vector<double> errors;
    double reported = 0.0;
    int count = 0;
    for (int k = 0; k < 20000; ++k) {
        p += LabVec_um{8.0 * kDt, 0.0} + LabVec_um{n01(rng), n01(rng)} * std::sqrt(2.0 * kD * kDt);
        est.push(k * kDt, p);
        if (k >= kN && k % kN == 0) {
            const VelocityEstimate e = est.lastN(kN);
            errors.push_back(e.velocity_um_s.y);
            reported += e.noise_um_s;
            ++count;
        }
    }
    double var = 0.0;
    for (double x : errors) {
        var += x * x;
    }
    const double empirical = std::sqrt(var / errors.size());
    const double expected = std::sqrt(2.0 * kD / ((kN - 1) * kDt));
    // 2000 independent windows: the empirical sigma is good to ~2 %; the per-window noise
    // estimate from 9 steps is unbiased to within ~5 % in the mean.
    EXPECT_NEAR(empirical, expected, 0.05 * expected);
    EXPECT_NEAR(reported / count, expected, 0.1 * expected);
}

// A camera at fps tracks a robot drifting 8 µm/s along x with diffusion D and a position
// error of sigma per frame (independent between frames). Returns, over non-overlapping windows
// of n positions, the mean reported variance of a velocity component and the empirical one.
struct NoiseCheck {
    double reported_var{0.0};
    double empirical_var{0.0};
    double expected_var{0.0};  // (2 D T + 2 sigma^2) / T^2, T the window's span
};

NoiseCheck checkNoiseModel(VelocityNoiseModel model, double fps, int n, double d_um2_s,
                           double sigma_um, int windows) {
    const double dt = 1.0 / fps;
    std::mt19937 rng(11);
    std::normal_distribution<double> n01(0.0, 1.0);
    VelocityEstimator est(static_cast<std::size_t>(n) + 8);
    est.setNoiseModel(model);
    LabVec_um truth{};
    double reported = 0.0;
    double empirical = 0.0;
    int count = 0;
    for (int k = 0; count < windows; ++k) {
        truth += LabVec_um{8.0 * dt, 0.0} +
                 LabVec_um{n01(rng), n01(rng)} * std::sqrt(2.0 * d_um2_s * dt);
        est.push(k * dt, truth + LabVec_um{n01(rng), n01(rng)} * sigma_um);
        if (k >= n && k % n == 0) {
            const VelocityEstimate e = est.lastN(n);
            empirical += e.velocity_um_s.y * e.velocity_um_s.y;
            reported += e.noise_um_s * e.noise_um_s;
            ++count;
        }
    }
    const double span_s = (n - 1) * dt;
    return {reported / count, empirical / count,
            (2.0 * d_um2_s * span_s + 2.0 * sigma_um * sigma_um) / (span_s * span_s)};
}

TEST(VelocityEstimator, CovarianceModelSeesThroughTheTrackersPositionErrorAtAFastCamera) {
    // 200 fps, 60 positions (0.295 s), D = 0.09 µm^2/s and 0.05 µm of position error: each
    // 5 ms step is mostly position error, which cancels in the window's mean but not in the
    // steps' scatter. Independent steps then count it 59 times instead of twice.
    const NoiseCheck independent =
        checkNoiseModel(VelocityNoiseModel::IndependentSteps, 200.0, 60, 0.09, 0.05, 1000);
    const NoiseCheck covariance =
        checkNoiseModel(VelocityNoiseModel::Covariance, 200.0, 60, 0.09, 0.05, 1000);
    // 1000 windows: the empirical variance is good to about 4.5 %.
    EXPECT_NEAR(covariance.empirical_var, covariance.expected_var, 0.12 * covariance.expected_var);
    EXPECT_NEAR(covariance.reported_var, covariance.expected_var, 0.12 * covariance.expected_var);
    EXPECT_GT(independent.reported_var, 4.0 * independent.expected_var)
        << "independent steps overstate a fast camera's velocity noise";
}

TEST(VelocityEstimator, CovarianceModelAgreesWithIndependentStepsForBrownianSteps) {
    // Without position error the steps are independent and both models are right.
    for (const VelocityNoiseModel model :
         {VelocityNoiseModel::IndependentSteps, VelocityNoiseModel::Covariance}) {
        const NoiseCheck c = checkNoiseModel(model, 30.0, 20, 0.09, 0.0, 1000);
        EXPECT_NEAR(c.reported_var, c.expected_var, 0.12 * c.expected_var);
        EXPECT_NEAR(c.empirical_var, c.expected_var, 0.12 * c.expected_var);
    }
}

TEST(VelocityEstimator, CovarianceModelNeedsEightSteps) {
    // Shorter windows cannot tell position error from diffusion: they keep independent steps.
    const auto noiseOver = [](VelocityNoiseModel model, int n) {
        VelocityEstimator est(64);
        est.setNoiseModel(model);
        std::mt19937 rng(3);
        std::normal_distribution<double> n01(0.0, 1.0);
        for (int k = 0; k < 40; ++k)
            est.push(k * 0.005, LabVec_um{0.04 * k, 0.0} + LabVec_um{n01(rng), n01(rng)} * 0.05);
        return est.lastN(n).noise_um_s;
    };
    const int short_window = VelocityEstimator::kMinCovarianceSteps;  // positions: one step fewer
    EXPECT_DOUBLE_EQ(noiseOver(VelocityNoiseModel::Covariance, short_window),
                     noiseOver(VelocityNoiseModel::IndependentSteps, short_window));
    EXPECT_LT(noiseOver(VelocityNoiseModel::Covariance, 30),
              0.7 * noiseOver(VelocityNoiseModel::IndependentSteps, 30));
}

TEST(VelocityEstimator, AdaptiveWindowGrowsWithTheNoise) {
    auto chosenN = [](double diffusion) {
        std::mt19937 rng(3);
        std::normal_distribution<double> n01(0.0, 1.0);
        VelocityEstimator est(128);
        LabVec_um p{};
        for (int k = 0; k < 100; ++k) {
            p += LabVec_um{8.0 / 30.0, 0.0} +
                 LabVec_um{n01(rng), n01(rng)} * std::sqrt(2.0 * diffusion / 30.0);
            est.push(k / 30.0, p);
        }
        const VelocityEstimate e = est.adaptive(8.0, 4, 90);
        EXPECT_TRUE(e.valid);
        if (e.samples < 90) {
            EXPECT_GE(e.heading_snr, 8.0) << "stops at the first N that reaches the target";
        }
        return e.samples;
    };
    const int quiet = chosenN(0.02);
    const int noisy = chosenN(0.5);
    // SNR grows like sqrt(T): 25x the diffusion needs several times the window.
    EXPECT_LT(quiet, noisy);
    EXPECT_GE(noisy, 2 * quiet);
}

// The adaptive window's bounds are durations: at 200 fps the same Brownian swimmer gets a
// window as long in seconds as at 30 fps (more positions), so its velocity is as good. With
// the bounds as frame counts (4..45) the 200 fps window was cut at 0.22 s.
TEST(VelocityEstimator, AdaptiveWindowSpansTheSameTimeAtAnyFrameRate) {
    const auto chosenSpan_s = [](double fps) {
        std::mt19937 rng(5);
        std::normal_distribution<double> n01(0.0, 1.0);
        VelocityEstimator est(512);
        LabVec_um p{};
        const double dt = 1.0 / fps;
        for (int k = 0; k < static_cast<int>(3.0 * fps); ++k) {
            p += LabVec_um{3.0 * dt, 0.0} +
                 LabVec_um{n01(rng), n01(rng)} * std::sqrt(2.0 * 0.3 * dt);
            est.push(k * dt, p);
        }
        const VelocityEstimate e =
            est.adaptive(8.0, est.positionsWithin(0.1), est.positionsWithin(1.47));
        EXPECT_TRUE(e.valid);
        return e.end_time_s - e.start_time_s;
    };
    const double at30 = chosenSpan_s(30.0);
    const double at200 = chosenSpan_s(200.0);
    EXPECT_GT(at30, 0.5);  // a slow, noisy swimmer: a long window, far above 45 frames at 200 fps
    EXPECT_GT(at200, 0.5 * at30);
    EXPECT_LT(at200, 2.0 * at30);
}

TEST(VelocityEstimator, PositionsWithinCountsTheNewestSpan) {
    VelocityEstimator est(64);
    EXPECT_EQ(est.positionsWithin(1.0), 0);
    for (int k = 0; k < 50; ++k)
        est.push(k / 30.0, {k * 0.1, 0.0});
    EXPECT_EQ(est.positionsWithin(0.0), 1);
    EXPECT_EQ(est.positionsWithin(0.1), 4);    // 3 intervals of 1/30 s
    EXPECT_EQ(est.positionsWithin(1.47), 45);  // 44 intervals: 1.4667 s
    EXPECT_EQ(est.positionsWithin(100.0), 50);
    // The longest window of an adaptive search that never reaches its target is n_max.
    EXPECT_EQ(est.adaptive(std::numeric_limits<double>::infinity(), 4, 45).samples, 45);
}

}  // namespace
}  // namespace microsteer::control
