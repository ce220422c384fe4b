// A bead on the glass in a rotating field: rolls perpendicular to the axis, faster with the
// frequency up to step-out, slower past it; spinning about z leaves it in place.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "microsteer/core/Angles.h"
#include "microsteer/core/RotatingField.h"
#include "microsteer/sim/MagneticRoller.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {
namespace {

// A roller without fuel and without thermal noise, alone: only the field moves it.
SimulationSettings quietRoller() {
    SimulationSettings s;
    s.distractor_count = 0;
    s.speed_um_s = 0.0;
    s.brownian = false;
    s.offset_deg = 30.0;
    return s;
}

struct RollRun {
    LabVec_um displacement_um{};
    double speed_um_s{0.0};
};

// Drives the world with the waveform sampled every internal step (as an amplifier that
// renders it itself would), lets it settle for `settle_s`, then measures over `measure_s`.
RollRun roll(const RotatingFieldWaveform& w, double settle_s = 1.0, double measure_s = 4.0) {
    World world(quietRoller());
    RotatingFieldGenerator generator;
    generator.setTarget(w);
    const double h = world.settings().internal_step_s;
    LabVec_um start{};
    const int settle_steps = static_cast<int>(std::lround(settle_s / h));
    const int total_steps = settle_steps + static_cast<int>(std::lround(measure_s / h));
    for (int i = 0; i <= total_steps; ++i) {
        if (i == settle_steps)
            start = world.groundTruth().particles[0].position_um;
        const FieldVector_mT b = generator.sample(i * h);
        world.setCoilCurrents({b.x, b.x, b.y, b.y, b.z, b.z});  // ideal pairs: 1 mT per A
        world.advance(h);
    }
    RollRun r;
    r.displacement_um = world.groundTruth().particles[0].position_um - start;
    r.speed_um_s = r.displacement_um.norm() / measure_s;
    return r;
}

RotatingFieldWaveform rolling(double f_Hz, double alpha_rad = 0.0) {
    return RotatingFieldWaveform{2.0, f_Hz, alpha_rad, kPi / 2, kPi / 2};
}

TEST(Rolling, SpeedGrowsWithFrequencyUpToStepOutThenFalls) {
    // k |B| = 6 rad/(s mT) x 2 mT = 12 rad/s: step-out at 12 / 2 pi = 1.9 Hz.
    const double v_05 = roll(rolling(0.5)).speed_um_s;
    const double v_10 = roll(rolling(1.0)).speed_um_s;
    const double v_16 = roll(rolling(1.6)).speed_um_s;
    const double v_40 = roll(rolling(4.0)).speed_um_s;
    const double v_60 = roll(rolling(6.0)).speed_um_s;
    // The measured curve, for docs/simulation.md (--gtest_output=json shows it).
    RecordProperty("speeds_um_s_at_0.5_1_1.6_4_6_Hz",
                   std::to_string(v_05) + " " + std::to_string(v_10) + " " + std::to_string(v_16) +
                       " " + std::to_string(v_40) + " " + std::to_string(v_60));
    EXPECT_GT(v_10, 1.5 * v_05);
    EXPECT_GT(v_16, 1.3 * v_10);
    EXPECT_LT(v_40, 0.7 * v_16);
    EXPECT_LT(v_60, 0.5 * v_16);
    EXPECT_GT(v_60, 0.0);
    // Below step-out the bead turns with the field: v = eps a 2 pi f (0.2 x 2.35 um x 2 pi).
    EXPECT_NEAR(v_10, 0.2 * 2.35 * 2 * kPi * 1.0, 0.2 * 2.35 * 2 * kPi * 0.2);
}

TEST(Rolling, RollsPerpendicularToTheAxisAtHeadingAlphaMinusNinetyDegrees) {
    for (double alpha_deg : {0.0, 70.0, -135.0}) {
        const RollRun r = roll(rolling(1.0, degToRad(alpha_deg)));
        const double heading = std::atan2(r.displacement_um.y, r.displacement_um.x);
        EXPECT_NEAR(wrapAngle_rad(heading - rollingHeading_rad(degToRad(alpha_deg))), 0.0,
                    degToRad(5.0))
            << alpha_deg;
    }
}

TEST(Rolling, ASpinningFieldLeavesTheBeadInPlace) {
    RotatingFieldWaveform spinning = rolling(1.0, 0.4);
    spinning.gamma_rad = 0.0;  // the axis is vertical
    const RollRun spin = roll(spinning);
    const RollRun roll_same_f = roll(rolling(1.0, 0.4));
    EXPECT_LT(spin.displacement_um.norm(), 0.05);
    EXPECT_GT(roll_same_f.displacement_um.norm(), 5.0);
}

TEST(Rolling, AFieldInThePlaneRollsNothing) {
    // Today's steering fields: the moment stays in the plane and turns about z only.
    MagneticRoller roller(0.3, 2.35, 6.0, 0.2);
    LabVec_um moved{};
    for (int i = 0; i < 4000; ++i)
        moved += roller.step(FieldVector_mT{std::cos(i * 0.002), std::sin(i * 0.002), 0.0}, 5e-4);
    EXPECT_EQ(moved.norm(), 0.0);
    EXPECT_NEAR(roller.moment().z(), 0.0, 1e-15);
}

TEST(Rolling, AStaticFieldAlignsTheMomentAndThenStops) {
    MagneticRoller roller(0.0, 2.35, 6.0, 0.2);
    const FieldVector_mT up_and_y{0.0, 1.0, 1.0};
    for (int i = 0; i < 20000; ++i)
        roller.step(up_and_y, 5e-4);
    EXPECT_NEAR(roller.moment().y(), std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(roller.moment().z(), std::sqrt(0.5), 1e-6);
    EXPECT_EQ(roller.step(up_and_y, 5e-4).norm() < 1e-9, true);
}

}  // namespace
}  // namespace microsteer::sim
