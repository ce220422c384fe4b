#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "ClosedLoopTrial.h"
#include "microsteer/control/PathPlanner.h"
#include "microsteer/control/PathTools.h"
#include "microsteer/control/SteeringController.h"

namespace microsteer::control {
namespace {

// A wall of beads along x = 50 from y = -30 to +30, 2 µm apart.
std::vector<LabVec_um> wall() {
    std::vector<LabVec_um> w;
    for (double y = -30.0; y <= 30.0 + 1e-9; y += 2.0) {
        w.push_back({50.0, y});
    }
    return w;
}

double minClearance(std::span<const LabVec_um> path, std::span<const LabVec_um> obstacles) {
    double best = 1e300;
    for (std::size_t i = 1; i < path.size(); ++i) {
        for (const LabVec_um& o : obstacles) {
            best = std::min(best, distanceToSegment_um(path[i - 1], path[i], o));
        }
    }
    return best;
}

TEST(PathPlanner, StraightLineWhenNothingIsInTheWay) {
    PathPlanner planner;
    std::vector<LabVec_um> out;
    const std::vector<LabVec_um> far{{50.0, 40.0}};
    ASSERT_TRUE(planner.plan({0, 0}, {100, 0}, far, 8.0, out));
    EXPECT_EQ(out.size(), 2u);
}

TEST(PathPlanner, FindsAPathAroundAWallWithTheClearance) {
    PathPlanner planner;
    std::vector<LabVec_um> out;
    const std::vector<LabVec_um> obstacles = wall();
    constexpr double kClearance = 8.0;
    ASSERT_TRUE(planner.plan({0, 0}, {100, 0}, obstacles, kClearance, out));
    ASSERT_GE(out.size(), 3u);
    EXPECT_EQ(out.front(), (LabVec_um{0, 0}));
    EXPECT_EQ(out.back(), (LabVec_um{100, 0}));
    // Line-of-sight shortcuts are checked against the discs with half a cell (1 µm) of slack.
    EXPECT_GE(minClearance(out, obstacles), kClearance - 1.0);
    // It goes round an end of the wall (|y| > 30 + clearance - slack somewhere).
    double max_abs_y = 0.0;
    for (const LabVec_um& p : out) {
        max_abs_y = std::max(max_abs_y, std::abs(p.y));
    }
    EXPECT_GT(max_abs_y, 30.0 + kClearance - 1.0);
    // And not absurdly far: the detour is shorter than 1.6x the straight line.
    EXPECT_LT(pathLength_um(out), 160.0);
}

TEST(PathPlanner, ReportsFailureWhenTheGoalIsWalledIn) {
    std::vector<LabVec_um> ring;
    for (int i = 0; i < 90; ++i) {
        ring.push_back(LabVec_um{100.0, 0.0} + LabVec_um::fromAngle(2.0 * kPi * i / 90.0, 20.0));
    }
    PathPlanner planner;
    std::vector<LabVec_um> out;
    EXPECT_FALSE(planner.plan({0, 0}, {100, 0}, ring, 6.0, out));
    EXPECT_EQ(out.size(), 2u) << "falls back to the straight line";
}

TEST(SteeringController, ReplansWhenAnObstacleMovesIntoThePath) {
    ControllerSettings s;
    s.planner_enabled = true;
    SteeringController c(s);
    c.setGoal(Goal{LabVec_um{100.0, 0.0}, {}});
    ControlInput in;
    in.robot_valid = true;
    in.robot_position_um = {0.0, 0.0};
    in.obstacle_radius_um = 2.35;
    std::vector<LabVec_um> obstacles{{50.0, 40.0}};
    in.obstacles_um = obstacles;
    c.update(in);
    EXPECT_LE(c.plannedPath().size(), 2u) << "clear line: no detour";
    // A particle drifts onto the line.
    obstacles[0] = {50.0, 0.5};
    in.time_s = 1.0;
    in.robot_position_um = {8.0, 0.0};
    in.obstacles_um = obstacles;
    const ControlOutput out = c.update(in);
    ASSERT_GE(c.plannedPath().size(), 3u) << "replanned around the obstacle";
    const double clearance = 2.35 + s.robot_radius_um + s.obstacle_margin_um;
    EXPECT_GE(minClearance(c.plannedPath(), obstacles), clearance - 0.5 * s.planner_cell_um);
    EXPECT_GT(c.pathNodes().size(), 3u);
    EXPECT_EQ(out.phase, ControlPhase::Approaching);
    // It moves further into the new path: replanned again (after the minimum interval).
    const std::vector<LabVec_um> first(c.plannedPath().begin(), c.plannedPath().end());
    obstacles.push_back(first[1]);
    in.obstacles_um = obstacles;
    in.time_s = 2.0;
    c.update(in);
    EXPECT_GE(minClearance(c.plannedPath(), obstacles), clearance - 0.5 * s.planner_cell_um);
}

TEST(SteeringController, ClosedLoopAroundAWallWithoutTouchingIt) {
    ControllerSettings s;
    s.planner_enabled = true;
    testing::TrialWorld w;
    w.swimmer.alpha_rad = degToRad(135.0);
    testing::KinematicSwimmer robot(w.swimmer, {0.0, 0.0}, 1.0, 11);
    SteeringController c(s);
    c.setGoal(Goal{LabVec_um{100.0, 0.0}, {}});
    const std::vector<LabVec_um> obstacles = wall();
    double closest = 1e300;
    FieldVector_mT field{};
    bool on = false;
    bool arrived = false;
    for (double t = 0.0; t < 60.0; t += 1.0 / 30.0) {
        ControlInput in;
        in.time_s = t;
        in.robot_position_um = robot.measured();
        in.robot_valid = true;
        in.obstacles_um = obstacles;
        in.obstacle_radius_um = 2.35;
        const ControlOutput out = c.update(in);
        for (const LabVec_um& o : obstacles) {
            closest = std::min(closest, (robot.position_um() - o).norm());
        }
        if (out.phase == ControlPhase::Holding) {
            arrived = true;
            break;
        }
        field = out.field_mT;
        on = out.field_on;
        robot.advance(1.0 / 30.0, field, on);
    }
    EXPECT_TRUE(arrived);
    // Contact would be at 2 x 2.35 = 4.7 µm centre to centre.
    EXPECT_GT(closest, 4.7);
}

}  // namespace
}  // namespace microsteer::control
