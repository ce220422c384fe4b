// Algorithm 1 on hand-computed cases. The golden numbers are worked out on paper:
// theta = atan2(B x v, B . v) is the angle from the applied field to the velocity, and the
// next field is the target vector rotated by -theta.

#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/control/PaperController.h"
#include "microsteer/core/Angles.h"

namespace microsteer::control {
namespace {

TEST(PaperController, AngleFromFieldToVelocityFromDotAndCross) {
    // B along +x, v along +y: B.v = 0, B x v = 1*2 - 0*0 = 2 > 0 -> +90 deg.
    EXPECT_NEAR(PaperController::measuredAngle_rad({1.0, 0.0}, {0.0, 2.0}), kPi / 2, 1e-12);
    // B along +y, v along +x: cross = 0*0 - 1*3 = -3 -> -90 deg.
    EXPECT_NEAR(PaperController::measuredAngle_rad({0.0, 1.0}, {3.0, 0.0}), -kPi / 2, 1e-12);
    // B = (1,0), v = (1,1): cos = 1/sqrt2, sin = 1/sqrt2 -> 45 deg.
    EXPECT_NEAR(PaperController::measuredAngle_rad({1.0, 0.0}, {1.0, 1.0}), kPi / 4, 1e-12);
    // B at 30 deg (|B| = 2), v at 100 deg (|v| = 5): 70 deg whatever the magnitudes.
    const Vec2 b = Vec2::fromAngle(degToRad(30.0), 2.0);
    const LabVec_um v = LabVec_um::fromAngle(degToRad(100.0), 5.0);
    EXPECT_NEAR(radToDeg(PaperController::measuredAngle_rad(b, v)), 70.0, 1e-9);
    // B = (1,0), v = (-1,-1e-9): just below -x -> close to -180 deg, not +180.
    EXPECT_NEAR(PaperController::measuredAngle_rad({1.0, 0.0}, {-1.0, -1e-9}), -kPi, 1e-6);
}

TEST(PaperController, NextFieldIsTheTargetVectorRotatedByMinusTheta) {
    // t = (10, 0), theta = 90 deg (cos 0, sin 1): B = [0 1; -1 0] (10, 0) = (0, -10) -> (0, -1).
    // Check: the robot moves 90 deg counter-clockwise of B, i.e. along (1, 0) = t.
    Vec2 b = PaperController::nextFieldDirection({10.0, 0.0}, 0.0, 1.0);
    EXPECT_NEAR(b.x, 0.0, 1e-12);
    EXPECT_NEAR(b.y, -1.0, 1e-12);
    // t = (0, 5), theta = 45 deg: B = (s*5, c*5) / 5 = (0.70711, 0.70711); the robot moves
    // 45 deg counter-clockwise of that, along +y = t.
    const double c = std::cos(kPi / 4);
    const double s = std::sin(kPi / 4);
    b = PaperController::nextFieldDirection({0.0, 5.0}, c, s);
    EXPECT_NEAR(b.x, 0.7071067811865476, 1e-12);
    EXPECT_NEAR(b.y, 0.7071067811865476, 1e-12);
    // t = (3, 4), theta = -60 deg: B = [c s; -s c] t with c = 0.5, s = -0.86603
    //   = (0.5*3 - 0.86603*4, 0.86603*3 + 0.5*4) = (-1.96410, 4.59808) / 5.
    b = PaperController::nextFieldDirection({3.0, 4.0}, 0.5, -std::sqrt(3.0) / 2);
    EXPECT_NEAR(b.x, -0.392820323, 1e-9);
    EXPECT_NEAR(b.y, 0.919615242, 1e-9);
}

TEST(PaperController, HoldsPlusXForNPositionsThenRotatesTheTargetVector) {
    constexpr int kN = 5;
    PaperController paper(kN);
    // The robot moves along +y at 8 µm/s while B is along +x (offset alpha = -90 deg).
    Vec2 b{};
    for (int i = 0; i < kN - 1; ++i) {
        b = paper.update(i / 30.0, {0.0, 8.0 * i / 30.0}, {10.0, 0.0});
        EXPECT_EQ(b.x, 1.0) << "the field stays along +x until N positions are in";
        EXPECT_EQ(b.y, 0.0);
    }
    b = paper.update((kN - 1) / 30.0, {0.0, 8.0 * (kN - 1) / 30.0}, {10.0, 0.0});
    // theta = +90 deg, t = (10, 0) -> B = (0, -1) (see the case above).
    EXPECT_NEAR(b.x, 0.0, 1e-12);
    EXPECT_NEAR(b.y, -1.0, 1e-12);
    EXPECT_NEAR(paper.offset_rad(), -kPi / 2, 1e-12);
    // The next N positions are measured under the new field: the robot now moves along +x
    // (theta = angle from (0,-1) to (1,0) = +90 deg again); target vector (0, 10).
    for (int i = 0; i < kN - 1; ++i) {
        b = paper.update(1.0 + i / 30.0, {8.0 * i / 30.0, 0.0}, {0.0, 10.0});
        EXPECT_NEAR(b.y, -1.0, 1e-12) << "held for N positions";
    }
    b = paper.update(1.0 + (kN - 1) / 30.0, {8.0 * (kN - 1) / 30.0, 0.0}, {0.0, 10.0});
    // [0 1; -1 0] (0, 10) = (10, 0) -> (1, 0).
    EXPECT_NEAR(b.x, 1.0, 1e-12);
    EXPECT_NEAR(b.y, 0.0, 1e-12);
    // A new target restarts along +x.
    paper.reset();
    EXPECT_EQ(paper.fieldDirection().x, 1.0);
    EXPECT_FALSE(paper.hasMeasurement());
}

}  // namespace
}  // namespace microsteer::control
