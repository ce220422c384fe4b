#include "microsteer/core/Angles.h"
#include "microsteer/core/Vec2.h"

#include <gtest/gtest.h>

namespace microsteer {
namespace {

TEST(Angles, WrapIntoHalfOpenInterval) {
    EXPECT_NEAR(wrapAngle_rad(3.0 * kPi), kPi, 1e-12);
    EXPECT_NEAR(wrapAngle_rad(-kPi), kPi, 1e-12);
    EXPECT_NEAR(wrapAngle_rad(2.5 * kPi), 0.5 * kPi, 1e-12);
    EXPECT_NEAR(wrapAngle_rad(-0.25), -0.25, 1e-12);
}

TEST(Vec2, CrossIsPositiveCounterClockwise) {
    const Vec2 x{1.0, 0.0};
    const Vec2 y{0.0, 1.0};
    EXPECT_GT(x.cross(y), 0.0);
    EXPECT_LT(y.cross(x), 0.0);
    const Vec2 r = x.rotated(kPi / 2);
    EXPECT_NEAR(r.x, 0.0, 1e-12);
    EXPECT_NEAR(r.y, 1.0, 1e-12);
    EXPECT_NEAR(Vec2::fromAngle(kPi / 3).angle_rad(), kPi / 3, 1e-12);
}

}  // namespace
}  // namespace microsteer
