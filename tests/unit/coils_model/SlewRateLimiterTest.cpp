#include "microsteer/coils/SlewRateLimiter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>

#include "RandomCoils.h"

namespace microsteer::coils {
namespace {

using namespace std::chrono_literals;
using testing::vec;

TEST(SlewRateLimiter, RampsAtTheRateAndReachesTheTarget) {
    SlewRateLimiter slew(20.0);
    const CoilCurrents_A target{1.0, 1.0, 0.0, 0.0, -0.5, 0.0};
    SlewedCurrents s = slew.step(target, 10ms);  // 0.2 A allowed on the largest coil
    EXPECT_TRUE(s.limited);
    EXPECT_NEAR(s.currents_A[0], 0.2, 1e-12);
    EXPECT_NEAR(s.currents_A[4], -0.1, 1e-12);  // same fraction of its step: direction kept
    EXPECT_NEAR(s.step_fraction, 0.2, 1e-12);
    for (int n = 0; n < 4; ++n)
        s = slew.step(target, 10ms);
    for (std::size_t k = 0; k < kCoilCount; ++k)
        EXPECT_NEAR(s.currents_A[k], target[k], 1e-12);
    // 5 × 0.2 A = 1 A up to rounding; the next step lands exactly, with no residue left.
    s = slew.step(target, 10ms);
    EXPECT_EQ(s.currents_A, target);
    s = slew.step(target, 10ms);
    EXPECT_FALSE(s.limited);
}

TEST(SlewRateLimiter, LimitHoldsAndStepsKeepTheirDirectionForRandomSequences) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> current(-2.0, 2.0);
    std::uniform_int_distribution<int> dt_us(-1000, 50000);  // includes 0 and negative dt
    std::uniform_real_distribution<double> rate(0.5, 100.0);
    for (int sequence = 0; sequence < 200; ++sequence) {
        const double max_slew = rate(rng);
        SlewRateLimiter slew(max_slew);
        CoilCurrents_A previous{};
        for (int n = 0; n < 200; ++n) {
            CoilCurrents_A target;
            for (double& i : target)
                i = current(rng);
            const auto dt = std::chrono::microseconds(dt_us(rng));
            const SlewedCurrents s = slew.step(target, dt);
            const double dt_s = std::chrono::duration<double>(dt).count();
            const double allowed = dt_s > 0.0 ? max_slew * dt_s : 0.0;
            const Eigen::Matrix<double, 6, 1> step = vec(s.currents_A) - vec(previous);
            const Eigen::Matrix<double, 6, 1> wanted = vec(target) - vec(previous);
            // The rate holds up to rounding of currents of at most 2 A (ulp 4.4e-16 A per
            // operation): 1e-15 A, far below any amplifier's resolution.
            for (std::size_t k = 0; k < kCoilCount; ++k)
                ASSERT_LE(std::abs(s.currents_A[k] - previous[k]), allowed + 1e-15)
                    << "coil " << k << " sequence " << sequence << " step " << n;
            // The step is a non-negative multiple of the wanted step: no component across it
            // (the field does not turn off the straight path) and no overshoot.
            if (step.norm() > 0.0) {
                const Eigen::Matrix<double, 6, 1> along = wanted.normalized();
                EXPECT_LE((step - step.dot(along) * along).norm(), 1e-9 * step.norm());
                EXPECT_GT(step.dot(along), 0.0);
                EXPECT_LE(step.norm(), wanted.norm() * (1.0 + 1e-12));
            }
            // Tight: the largest coil moves by exactly min(allowed, what is left), so the ramp
            // never stalls short of the target.
            EXPECT_NEAR(step.cwiseAbs().maxCoeff(), std::min(allowed, wanted.cwiseAbs().maxCoeff()),
                        1e-12);
            EXPECT_EQ(s.currents_A, slew.current_A());
            previous = s.currents_A;
        }
    }
}

TEST(SlewRateLimiter, StopReachesZeroAtOnce) {
    SlewRateLimiter slew(1.0);  // slow: a ramp from 2 A would take 2 s
    for (int n = 0; n < 400; ++n)
        (void)slew.step(CoilCurrents_A{2, -2, 2, -2, 2, -2}, 10ms);
    ASSERT_NEAR(slew.current_A()[0], 2.0, 1e-9);
    EXPECT_EQ(slew.stop(), CoilCurrents_A{});
    EXPECT_EQ(slew.current_A(), CoilCurrents_A{});
    // After a stop the next command ramps from zero again.
    const SlewedCurrents s = slew.step(CoilCurrents_A{2, -2, 2, -2, 2, -2}, 10ms);
    EXPECT_NEAR(s.currents_A[0], 0.01, 1e-12);
}

TEST(SlewRateLimiter, NonFiniteTargetRampsTowardZero) {
    SlewRateLimiter slew(10.0);
    for (int n = 0; n < 100; ++n)
        (void)slew.step(CoilCurrents_A{1, 1, 1, 1, 1, 1}, 10ms);
    const SlewedCurrents s = slew.step(CoilCurrents_A{std::nan(""), 0, 0, 0, 0, 0}, 10ms);
    EXPECT_TRUE(s.limited);
    for (double i : s.currents_A)
        EXPECT_NEAR(i, 0.9, 1e-12);
}

TEST(SlewRateLimiter, RejectsInvalidRate) {
    EXPECT_THROW(SlewRateLimiter(0.0), std::invalid_argument);
    EXPECT_THROW(SlewRateLimiter(-1.0), std::invalid_argument);
    EXPECT_THROW(SlewRateLimiter(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace microsteer::coils
