#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ClosedLoopTrial.h"
#include "microsteer/control/SteeringController.h"

namespace microsteer::control {
namespace {

ControlInput at(double t, LabVec_um p, bool valid = true) {
    ControlInput in;
    in.time_s = t;
    in.robot_position_um = p;
    in.robot_valid = valid;
    return in;
}

TEST(SteeringController, IdleWithoutGoalAndFieldOffWithoutTrack) {
    SteeringController c;
    ControlOutput out = c.update(at(0.0, {0, 0}));
    EXPECT_EQ(out.phase, ControlPhase::Idle);
    EXPECT_FALSE(out.field_on);
    c.setGoal(Goal{LabVec_um{100.0, 0.0}, {}});
    out = c.update(at(0.1, {0, 0}));
    EXPECT_TRUE(out.field_on);
    EXPECT_EQ(out.phase, ControlPhase::Approaching);
    EXPECT_NEAR(std::hypot(out.field_mT.x, out.field_mT.y), 1.0, 1e-12) << "default 1 mT";
    EXPECT_DOUBLE_EQ(out.field_mT.z, 0.0);
    EXPECT_NEAR(out.distance_to_goal_um, 100.0, 1e-12);
    out = c.update(at(0.2, {0, 0}, false));
    EXPECT_FALSE(out.field_on);
    EXPECT_EQ(out.phase, ControlPhase::Approaching) << "the goal survives a lost frame";
    c.clearGoal();
    out = c.update(at(0.3, {0, 0}));
    EXPECT_EQ(out.phase, ControlPhase::Idle);
    EXPECT_FALSE(out.field_on);
}

TEST(SteeringController, PaperModeStartsAlongPlusX) {
    SteeringController c(ControllerSettings::forMode(ControllerMode::Paper));
    c.setGoal(Goal{LabVec_um{0.0, 100.0}, {}});
    const ControlOutput out = c.update(at(0.0, {0, 0}));
    EXPECT_NEAR(out.field_mT.x, 1.0, 1e-12);
    EXPECT_NEAR(out.field_mT.y, 0.0, 1e-12);
    EXPECT_EQ(out.window_n, 10);
}

TEST(SteeringController, PathWithStopEndsDoneWithTheFieldOff) {
    ControllerSettings s;
    s.end_of_path = EndOfPath::Stop;
    testing::TrialWorld w;
    w.swimmer.alpha_rad = degToRad(-100.0);
    testing::KinematicSwimmer robot(w.swimmer, {0.0, 0.0}, 0.0, 3);
    SteeringController c(s);
    c.setGoal(Goal{std::nullopt, {{0.0, 0.0}, {30.0, 0.0}, {30.0, 30.0}}});
    EXPECT_GT(c.pathNodes().size(), 6u) << "resampled at 8 µm";
    ControlOutput out;
    for (double t = 0.0; t < 30.0; t += 1.0 / 30.0) {
        out = c.update(at(t, robot.measured()));
        if (out.phase == ControlPhase::Done) {
            break;
        }
        EXPECT_EQ(out.phase, ControlPhase::FollowingPath);
        EXPECT_EQ(out.node_count, static_cast<int>(c.pathNodes().size()));
        robot.advance(1.0 / 30.0, out.field_mT, out.field_on);
    }
    EXPECT_EQ(out.phase, ControlPhase::Done);
    EXPECT_FALSE(out.field_on);
    EXPECT_LT((robot.position_um() - LabVec_um{30.0, 30.0}).norm(), s.arrival_threshold_um + 1.0);
}

TEST(SteeringController, LearnsTheOffsetWhileApproaching) {
    testing::TrialWorld w;
    w.swimmer.alpha_rad = degToRad(150.0);
    testing::KinematicSwimmer robot(w.swimmer, {0.0, 0.0}, 2.0, 9);
    SteeringController c;
    c.setGoal(Goal{LabVec_um{-150.0, 0.0}, {}});
    ControlOutput out;
    for (double t = 0.0; t < 8.0; t += 1.0 / 30.0) {
        out = c.update(at(t, robot.measured()));
        robot.advance(1.0 / 30.0, out.field_mT, out.field_on);
    }
    // After 8 s of straight approach the estimate is within a few degrees (omega0 adds ~1).
    EXPECT_LT(std::abs(radToDeg(wrapAngle_rad(out.offset_estimate_rad - robot.alpha_rad()))), 5.0);
    EXPECT_GT(out.offset_confidence, 0.8);
    // The field points at (desired heading + offset): the robot heads at the target.
    const double heading_error = wrapAngle_rad(out.velocity_um_s.angle_rad() - kPi);
    EXPECT_LT(std::abs(radToDeg(heading_error)), 20.0);
    EXPECT_GE(out.heading_snr, 8.0);
    EXPECT_GE(out.window_n, 4);
}

}  // namespace
}  // namespace microsteer::control

namespace microsteer::control {
namespace {

// A coil layer that turns the field at most 30 deg/s toward the request (a slew limit).
// Without applied_field_mT the controller learns from fields the robot never felt and, in
// this setting, misses the target for every alpha below (measured); with it, it arrives.
double runWithSlowField(bool tell_controller, double alpha_deg, unsigned seed,
                        double* offset_error_deg) {
    testing::TrialWorld w;
    w.swimmer.alpha_rad = degToRad(alpha_deg);
    testing::KinematicSwimmer robot(w.swimmer, {0.0, 0.0}, 0.5, seed);
    SteeringController c;
    const LabVec_um target{150.0, 0.0};
    c.setGoal(Goal{target, {}});
    double applied_angle = 0.0;
    constexpr double kMaxStep = degToRad(30.0) / 30.0;
    for (double t = 0.0; t < 60.0; t += 1.0 / 30.0) {
        ControlInput in = at(t, robot.measured());
        if (tell_controller && t > 0.0) {
            in.applied_field_mT =
                FieldVector_mT{std::cos(applied_angle), std::sin(applied_angle), 0.0};
        }
        const ControlOutput out = c.update(in);
        if (out.phase == ControlPhase::Holding) {
            *offset_error_deg =
                radToDeg(wrapAngle_rad(out.offset_estimate_rad - robot.alpha_rad()));
            return t;
        }
        const double want = std::atan2(out.field_mT.y, out.field_mT.x);
        applied_angle += std::clamp(wrapAngle_rad(want - applied_angle), -kMaxStep, kMaxStep);
        robot.advance(1.0 / 30.0, {std::cos(applied_angle), std::sin(applied_angle), 0.0}, true);
    }
    *offset_error_deg = 180.0;
    return 1e9;
}

TEST(SteeringController, LearnsFromTheAppliedFieldWhenALimiterSlowsIt) {
    for (const double alpha : {-150.0, -60.0, 45.0, 170.0}) {
        double error = 0.0;
        const double t = runWithSlowField(true, alpha, 21, &error);
        // The straight-line time is 18.75 s; a 30 deg/s slew costs up to ~6 s per
        // reversal. 3x is the success bound.
        EXPECT_LT(t, 3.0 * 18.75) << alpha;
        // The estimate is from the real field, so it is as good as without a limiter.
        EXPECT_LT(std::abs(error), 8.0) << alpha;
    }
}

}  // namespace
}  // namespace microsteer::control
