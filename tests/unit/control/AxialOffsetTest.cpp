// An induced moment (sim magnetic_model "induced") swims along either end of its easy axis:
// the offset is known only modulo 180 deg, and the controller must not ask for a turn the
// robot could make the wrong way round.

#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/control/AdaptiveController.h"
#include "microsteer/control/AxialIdentification.h"
#include "microsteer/control/OffsetEstimator.h"
#include "microsteer/core/Angles.h"

namespace microsteer::control {
namespace {

// The field along +x from t = 0; the robot swims at -alpha from it, or at 180 deg - alpha
// (both are stable under an induced moment): every other sample the other way.
void feedBothBranches(OffsetEstimator& e, double alpha_rad, int samples) {
    e.noteField(0.0, Vec2{1.0, 0.0}, true);
    for (int i = 0; i < samples; ++i) {
        const double t = 0.5 + 0.1 * i;
        const double heading = -alpha_rad + (i % 2 == 0 ? 0.0 : kPi);
        e.addSample(t, t + 0.3, LabVec_um::fromAngle(heading, 8.0), 10.0);
        e.noteField(t + 0.3, Vec2{1.0, 0.0}, true);
    }
}

TEST(AxialOffset, TheEstimateIsTheAxisWhicheverEndTheRobotSwimsAlong) {
    for (double alpha_deg : {-150.0, -60.0, 10.0, 80.0, 170.0}) {
        OffsetEstimatorSettings s;
        s.axial = true;
        OffsetEstimator axial(s);
        feedBothBranches(axial, degToRad(alpha_deg), 30);
        ASSERT_TRUE(axial.hasEstimate());
        // Modulo 180 deg, in (-90, 90].
        EXPECT_NEAR(wrapAngle_rad(2.0 * (axial.estimate_rad() - degToRad(alpha_deg))), 0.0, 1e-9)
            << alpha_deg;
        EXPECT_LE(std::abs(axial.estimate_rad()), kPi / 2 + 1e-12);
        EXPECT_GT(axial.confidence(), 0.9);
        // A dipole's estimator averages the two ends to nothing.
        OffsetEstimator vector;
        feedBothBranches(vector, degToRad(alpha_deg), 30);
        EXPECT_LT(vector.confidence(), 0.1) << alpha_deg;
    }
}

TEST(AxialOffset, TheOtherEndIsNoOutlierButAQuarterTurnIs) {
    OffsetEstimatorSettings s;
    s.axial = true;
    OffsetEstimator e(s);
    feedBothBranches(e, degToRad(30.0), 20);
    ASSERT_GT(e.confidence(), 0.5);
    const double t = 2.5;  // inside the 4 s window of the others
    EXPECT_TRUE(e.addSample(t, t + 0.3, LabVec_um::fromAngle(degToRad(-30.0 + 180.0), 8.0), 10.0));
    EXPECT_FALSE(e.addSample(t, t + 0.3, LabVec_um::fromAngle(degToRad(-30.0 + 90.0), 8.0), 10.0));
}

// A robot with offset 0 that turns to the field at once is steered along +x for 4 s (long
// enough for the axial controller to identify its offset in steps), then asked to reach a
// point behind it. Returns the field and the measured heading then.
struct FieldAndHeading {
    Vec2 field;
    double heading_rad;
};
FieldAndHeading fieldForAPointBehind(bool axial) {
    ControllerSettings s;
    s.axial_offset = axial;
    AdaptiveController c(s);
    const double dt = 1.0 / 30.0;
    LabVec_um p{};
    for (int i = 0; i < 120; ++i) {
        const double t = i * dt;
        c.observe(t, p);
        const Vec2 field = c.fieldDirectionToward(p + LabVec_um{1000.0, 0.0});
        c.noteField(t, field, true);
        p += LabVec_um{field.x, field.y} * (8.0 * dt);
    }
    EXPECT_TRUE(c.offset().hasEstimate());
    EXPECT_NEAR(radToDeg(c.offset().estimate_rad()), 0.0, 0.5);
    c.observe(120 * dt, p);
    const double heading = c.velocity().velocity_um_s.angle_rad();
    return {c.fieldDirectionToward(p + LabVec_um{-50.0, -10.0}), heading};
}

TEST(AxialOffset, TheControllerAsksForAtMostTheMaximumTurnPerFrame) {
    // Aimed back, an induced moment would find the field's other end nearer than this one and
    // would keep going: the axial controller turns it 45 deg at a time.
    const FieldAndHeading axial = fieldForAPointBehind(true);
    EXPECT_NEAR(radToDeg(wrapAngle_rad(axial.field.angle_rad() - axial.heading_rad)), -45.0, 0.5);
    const FieldAndHeading vector = fieldForAPointBehind(false);
    EXPECT_NEAR(std::abs(radToDeg(vector.field.angle_rad())), 180.0 - radToDeg(std::atan(0.2)),
                2.0);
}

TEST(AxialIdentification, StepsAreAtLeastTheProbeAndAtMostTheTurnLimitAndKeepTheirSide) {
    AxialIdentification id({degToRad(25.0), degToRad(45.0), degToRad(20.0), 0.2});
    id.hold({1.0, 0.0}, 0.0);
    EXPECT_FALSE(id.judges(0.1));  // before the settle time
    EXPECT_TRUE(id.judges(0.2));
    EXPECT_EQ(id.judge(0.0), ProbeVerdict::First);
    EXPECT_TRUE(id.readyToStep());
    EXPECT_FALSE(id.judges(0.5));  // one judged sample per step
    const auto deg = [](Vec2 v) { return radToDeg(v.angle_rad()); };
    EXPECT_NEAR(deg(id.step(Vec2::fromAngle(degToRad(5.0)), 1.0)), 25.0, 1e-9);
    EXPECT_NEAR(deg(id.step(Vec2::fromAngle(degToRad(-170.0)), 2.0)), 70.0, 1e-9);
    // 180 deg away is ambiguous: the side already chosen is kept.
    EXPECT_NEAR(deg(id.step(Vec2::fromAngle(degToRad(70.0 - 179.0)), 3.0)), 115.0, 1e-9);
    EXPECT_NEAR(deg(id.step(Vec2::fromAngle(degToRad(115.0 + 179.0)), 4.0)), 160.0, 1e-9);
}

TEST(AxialIdentification, OnlySamplesThatAgreeAcrossAStepIdentifyTheOffset) {
    const double alpha = degToRad(30.0);
    AxialIdentification id({degToRad(25.0), degToRad(45.0), degToRad(20.0), 0.2});
    id.hold({1.0, 0.0}, 0.0);
    // A robot near the quarter turn barely turns: its first sample is off by ~90 deg.
    EXPECT_EQ(id.judge(alpha + degToRad(85.0)), ProbeVerdict::First);
    id.step(Vec2::fromAngle(degToRad(45.0)), 1.0);
    // After the step it has turned onto a branch: the sample is the offset (other end).
    EXPECT_EQ(id.judge(alpha + kPi), ProbeVerdict::Disagrees);
    EXPECT_FALSE(id.identified());
    // The same field again is no step: agreement under it proves nothing.
    id.hold(Vec2::fromAngle(degToRad(45.0)), 2.0);
    EXPECT_EQ(id.judge(alpha), ProbeVerdict::Agrees);
    EXPECT_FALSE(id.identified());
    id.step(Vec2::fromAngle(degToRad(90.0)), 3.0);
    EXPECT_EQ(id.judge(alpha + degToRad(5.0)), ProbeVerdict::Agrees);
    EXPECT_TRUE(id.identified());
}

}  // namespace
}  // namespace microsteer::control
