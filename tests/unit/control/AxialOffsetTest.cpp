// An induced moment (sim magnetic_model "induced") swims along either end of its easy axis:
// the offset is known only modulo 180 deg, and the controller must not ask for a turn the
// robot could make the wrong way round.

#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/control/AdaptiveController.h"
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

// A robot that has swum along +x under a field along +x (offset 0) is asked to reach a point
// straight behind it.
Vec2 fieldForAPointBehind(bool axial) {
    ControllerSettings s;
    s.axial_offset = axial;
    AdaptiveController c(s);
    const double dt = 1.0 / 30.0;
    for (int i = 0; i < 60; ++i) {
        const double t = i * dt;
        c.observe(t, LabVec_um{8.0 * t, 0.0});
        c.noteField(t, Vec2{1.0, 0.0}, true);
    }
    EXPECT_TRUE(c.offset().hasEstimate());
    EXPECT_NEAR(c.offset().estimate_rad(), 0.0, 1e-6);
    return c.fieldDirectionToward(LabVec_um{-50.0, -1.0});
}

TEST(AxialOffset, TheControllerAsksForAtMostTheMaximumTurnPerFrame) {
    // Aimed straight back, an induced moment would find the field's other end as near as
    // this one and might keep going: the axial controller turns it 45 deg at a time.
    const Vec2 axial = fieldForAPointBehind(true);
    EXPECT_NEAR(radToDeg(axial.angle_rad()), -45.0, 1e-6);
    const Vec2 vector = fieldForAPointBehind(false);
    EXPECT_GT(std::abs(radToDeg(vector.angle_rad())), 178.0);
}

}  // namespace
}  // namespace microsteer::control
