// The live handedness check: a robot that turns against the field's turns trips it; one that
// follows the field, motion unrelated to the field and headings on one axis never do.

#include "microsteer/control/HandednessCheck.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "microsteer/core/Angles.h"

namespace microsteer::control {
namespace {

constexpr double kFps = 30.0;
constexpr double kSpeed_um_s = 8.0;

// Feeds `seconds` of a robot whose field heading turns by `field_step_deg` every second and
// whose motion follows it with `sense` (+1 the same way, -1 against), plus heading and position
// noise. Returns the check after the run.
HandednessCheck feed(double seconds, double field_step_deg, double sense, double noise_deg,
                     double position_noise_um, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> heading_noise(0.0, degToRad(noise_deg));
    std::normal_distribution<double> position_noise(0.0, position_noise_um);
    HandednessCheck check;
    LabVec_um p{100.0, 100.0};
    for (int n = 0; n < static_cast<int>(seconds * kFps); ++n) {
        const double t = n / kFps;
        const double field = degToRad(field_step_deg) * std::floor(t);
        const double motion = sense * field + 0.7 + heading_noise(rng);
        p += LabVec_um::fromAngle(motion, kSpeed_um_s / kFps);
        const LabVec_um seen = p + LabVec_um{position_noise(rng), position_noise(rng)};
        check.add(t, field, seen);
        if (check.tripped())
            break;
    }
    return check;
}

TEST(HandednessCheck, ARobotTurningAgainstTheFieldTripsIt) {
    for (const double step : {30.0, -45.0, 90.0, 120.0}) {
        const HandednessCheck check = feed(20.0, step, -1.0, 3.0, 0.1, 1);
        EXPECT_TRUE(check.tripped()) << step;
        EXPECT_GT(check.mirroredAgreement(), 0.8);
        EXPECT_LT(check.configuredAgreement(), 0.4);
        EXPECT_NE(check.describe().find("mirrored"), std::string::npos);
    }
}

TEST(HandednessCheck, ARobotFollowingTheFieldNeverTripsIt) {
    for (std::uint64_t seed = 1; seed <= 50; ++seed) {
        for (const double step : {20.0, -35.0, 60.0, 150.0}) {
            const HandednessCheck check = feed(60.0, step, +1.0, 8.0, 0.3, seed);
            EXPECT_FALSE(check.tripped()) << "seed " << seed << " step " << step;
        }
    }
}

// Headings on one axis (a field that barely turns, or flips by half a turn) cannot tell the
// two relations apart: no verdict, whatever the robot does.
TEST(HandednessCheck, HeadingsOnOneAxisGiveNoVerdict) {
    for (const double step : {2.0, 180.0}) {
        const HandednessCheck check = feed(60.0, step, -1.0, 2.0, 0.1, 3);
        EXPECT_FALSE(check.tripped()) << step;
    }
}

// A field that swings faster than the robot can turn (Algorithm 1 orbiting its target) says
// nothing about handedness: the robot's motion is unrelated to it, and the check never trips.
TEST(HandednessCheck, MotionUnrelatedToTheFieldNeverTripsIt) {
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> any(-kPi, kPi);
    for (int run = 0; run < 50; ++run) {
        HandednessCheck check;
        LabVec_um p{};
        double field = any(rng);
        double motion = any(rng);
        for (int n = 0; n < static_cast<int>(60 * kFps); ++n) {
            if (n % 15 == 0) {  // a new field and a new, unrelated direction every 0.5 s
                field = any(rng);
                motion = any(rng);
            }
            p += LabVec_um::fromAngle(motion, kSpeed_um_s / kFps);
            check.add(n / kFps, field, p);
        }
        EXPECT_FALSE(check.tripped()) << "run " << run << ": " << check.describe();
    }
}

TEST(HandednessCheck, AStillRobotGivesNoVerdictAndResetForgets) {
    HandednessCheck check;
    for (int n = 0; n < 600; ++n)
        check.add(n / kFps, degToRad(40.0) * std::floor(n / kFps), LabVec_um{5.0, 5.0});
    EXPECT_FALSE(check.tripped());
    EXPECT_EQ(check.blocksInWindow(), 0);
    HandednessCheck against = feed(20.0, 40.0, -1.0, 1.0, 0.0, 2);
    ASSERT_TRUE(against.tripped());
    against.reset();
    EXPECT_FALSE(against.tripped());
    EXPECT_EQ(against.blocksInWindow(), 0);
}

}  // namespace
}  // namespace microsteer::control
