// The cap's offset samples fused over a track: the circular mean and the Rayleigh confidence.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "microsteer/control/CapOffsetFusion.h"
#include "microsteer/core/Angles.h"

namespace microsteer::control {
namespace {

TEST(RayleighTest, MatchesTheLargeSampleLimitAndTheEdges) {
    // No samples, or samples without a resultant: nothing is shown.
    EXPECT_DOUBLE_EQ(rayleighUniformProbability(0, 1.0), 1.0);
    EXPECT_NEAR(rayleighUniformProbability(12, 0.0), 1.0, 1e-12);
    // n = 50, mean resultant 0.2: Z = n R^2 = 2 and the approximation is exactly e^-Z.
    EXPECT_NEAR(rayleighUniformProbability(50, 0.2), std::exp(-2.0), 1e-12);
    // Ten equal directions: certain.
    EXPECT_LT(rayleighUniformProbability(10, 1.0), 1e-6);
}

TEST(CapOffsetFusion, AgreeingSamplesGrowTheConfidenceScatteredOnesDoNot) {
    CapOffsetFusion fusion;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, degToRad(6.0));  // a strong cap's error
    const double alpha = degToRad(40.0);
    double previous = 0.0;
    for (int i = 0; i < 10; ++i) {
        fusion.addSample(i / 30.0, alpha + noise(rng));
        EXPECT_GE(fusion.confidence(), previous) << "sample " << i;
        previous = fusion.confidence();
    }
    EXPECT_EQ(fusion.samples(), 10);
    EXPECT_NEAR(fusion.estimate_rad(), alpha, degToRad(5.0));
    EXPECT_GT(fusion.confidence(), 0.999);

    // Directions with no preference (a faint cap's noise): the confidence stays low.
    CapOffsetFusion scattered;
    for (int i = 0; i < 12; ++i) {
        scattered.addSample(i / 30.0, degToRad(30.0 * i));
    }
    EXPECT_LT(scattered.confidence(), 0.01);
}

TEST(CapOffsetFusion, UniformSamplesPassTheThresholdAsRarelyAsTheTestSays) {
    // The confidence is calibrated: 20 uniform directions reach 0.99 in about 1 % of tracks.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> any(-kPi, kPi);
    int false_alarms = 0;
    const int tracks = 2000;
    for (int t = 0; t < tracks; ++t) {
        CapOffsetFusion fusion;
        for (int i = 0; i < 20; ++i) {
            fusion.addSample(i / 30.0, any(rng));
        }
        false_alarms += fusion.confidence() >= 0.99 ? 1 : 0;
    }
    EXPECT_GT(false_alarms, 0.3 * 0.01 * tracks);
    EXPECT_LT(false_alarms, 2.0 * 0.01 * tracks);
}

TEST(CapOffsetFusion, AxialSamplesFromBothBranchesAgree) {
    // An induced moment: the robot swims along either end of its axis, so the samples come as
    // alpha and alpha + 180 deg; as axes they agree, as directions they cancel.
    CapOffsetFusion axial(CapOffsetFusionSettings{4.0, true, 64});
    CapOffsetFusion polar(CapOffsetFusionSettings{4.0, false, 64});
    const double alpha = degToRad(-70.0);
    for (int i = 0; i < 10; ++i) {
        const double s = alpha + (i % 2 == 0 ? 0.0 : kPi);
        axial.addSample(i / 30.0, s);
        polar.addSample(i / 30.0, s);
    }
    EXPECT_NEAR(axial.estimate_rad(), alpha, 1e-9);
    EXPECT_GT(axial.confidence(), 0.999);
    EXPECT_LT(polar.resultantLength(), 1e-9);
    EXPECT_LT(polar.confidence(), 0.01);
}

TEST(CapOffsetFusion, ForgetsSamplesOlderThanTheWindow) {
    CapOffsetFusion fusion(CapOffsetFusionSettings{1.0, false, 64});
    for (int i = 0; i < 10; ++i) {
        fusion.addSample(0.01 * i, degToRad(100.0));
    }
    // The offset changed: after the window only the new samples count.
    for (int i = 0; i < 5; ++i) {
        fusion.addSample(2.0 + 0.01 * i, degToRad(-20.0));
    }
    EXPECT_EQ(fusion.samples(), 5);
    EXPECT_NEAR(fusion.estimate_rad(), degToRad(-20.0), 1e-9);
    fusion.reset();
    EXPECT_EQ(fusion.samples(), 0);
    EXPECT_DOUBLE_EQ(fusion.confidence(), 0.0);
}

}  // namespace
}  // namespace microsteer::control
