// The left stick as a field direction: counter-clockwise from +x with +y up, while the
// controller's y axis points down; a dead zone of a quarter of full tilt.

#include "microsteer/input/StickDirection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace microsteer::input {
namespace {

double directionOf(double x_right, double y_down) {
    const StickReading r = stickReading(x_right, y_down);
    EXPECT_TRUE(r.direction_deg.has_value()) << x_right << ", " << y_down;
    return r.direction_deg.value_or(std::numeric_limits<double>::quiet_NaN());
}

TEST(StickDirection, UpOnTheStickIsPlusNinetyDegrees) {
    // Pushed away from the user, a controller reports y = -1 (its y axis points down).
    EXPECT_DOUBLE_EQ(directionOf(0.0, -1.0), 90.0);
    EXPECT_DOUBLE_EQ(directionOf(0.0, 1.0), -90.0);
    EXPECT_DOUBLE_EQ(directionOf(1.0, 0.0), 0.0);
    // Straight left is +180 (the compass's range is (-180, 180]), also for y = -0.
    EXPECT_DOUBLE_EQ(directionOf(-1.0, 0.0), 180.0);
    EXPECT_DOUBLE_EQ(directionOf(-1.0, -0.0), 180.0);
    EXPECT_NEAR(directionOf(0.7, -0.7), 45.0, 1e-12);
    EXPECT_NEAR(directionOf(-0.7, 0.7), -135.0, 1e-12);
}

TEST(StickDirection, EveryDirectionRoundTrips) {
    for (int deg = -175; deg <= 180; deg += 5) {
        const double a = deg * std::numbers::pi / 180.0;
        EXPECT_NEAR(directionOf(std::cos(a), -std::sin(a)), deg, 1e-9) << deg;
    }
}

TEST(StickDirection, InsideTheDeadZoneThereIsNoDirection) {
    EXPECT_DOUBLE_EQ(kDefaultDeadZone, 0.25);
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {0.2, 0.0}, {0.0, -0.24}, {0.17, 0.17}}) {
        const StickReading r = stickReading(x, y);
        EXPECT_FALSE(r.direction_deg.has_value()) << x << ", " << y;
        EXPECT_EQ(r.deflection, 0.0);
    }
    // Just outside: a direction, and a deflection that starts from zero.
    const StickReading edge = stickReading(0.26, 0.0);
    ASSERT_TRUE(edge.direction_deg.has_value());
    EXPECT_NEAR(edge.deflection, 0.01 / 0.75, 1e-12);
}

TEST(StickDirection, DeflectionRisesLinearlyToFullTiltAndIsClamped) {
    EXPECT_NEAR(stickReading(0.625, 0.0).deflection, 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(stickReading(0.0, -1.0).deflection, 1.0);
    // A square gate's corner reads sqrt(2) of full tilt.
    EXPECT_DOUBLE_EQ(stickReading(1.0, 1.0).deflection, 1.0);
    // Another dead zone is honoured.
    EXPECT_FALSE(stickReading(0.4, 0.0, 0.5).direction_deg.has_value());
    EXPECT_NEAR(stickReading(0.75, 0.0, 0.5).deflection, 0.5, 1e-12);
}

TEST(StickDirection, RawAxesAreFractionsOfFullTilt) {
    EXPECT_DOUBLE_EQ(axisFraction(32767), 1.0);
    EXPECT_DOUBLE_EQ(axisFraction(-32768), -1.0);
    EXPECT_DOUBLE_EQ(axisFraction(0), 0.0);
    EXPECT_NEAR(axisFraction(16384), 0.5, 1e-4);
}

TEST(StickDirection, ANonFiniteAxisReadsAsCentred) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(stickReading(nan, nan).direction_deg.has_value());
    EXPECT_DOUBLE_EQ(directionOf(nan, -1.0), 90.0);
}

}  // namespace
}  // namespace microsteer::input
