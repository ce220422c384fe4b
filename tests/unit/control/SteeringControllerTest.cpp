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
