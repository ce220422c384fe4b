#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace microsteer::control
