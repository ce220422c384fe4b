#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ClosedLoopTrial.h"
#include "microsteer/control/PathFollower.h"
#include "microsteer/control/PathTools.h"

namespace microsteer::control {
namespace {

TEST(PathTools, ResamplesAStraightLineAtTheSpacing) {
    const std::vector<LabVec_um> line{{0.0, 0.0}, {100.0, 0.0}};
    const std::vector<LabVec_um> r = resamplePath(line, 10.0);
    ASSERT_EQ(r.size(), 11u);
    for (std::size_t i = 0; i < r.size(); ++i) {
        EXPECT_NEAR(r[i].x, 10.0 * i, 1e-9);
        EXPECT_NEAR(r[i].y, 0.0, 1e-12);
    }
}

TEST(PathTools, ResampledNodesAreEvenlySpacedAlongADensePolylineWithDuplicates) {
    // A quarter circle of radius 50 drawn as 400 mouse events, every point twice.
    std::vector<LabVec_um> drawn;
    for (int i = 0; i <= 400; ++i) {
        const double a = kPi / 2 * i / 400.0;
        drawn.push_back(LabVec_um::fromAngle(a, 50.0));
        drawn.push_back(LabVec_um::fromAngle(a, 50.0));
    }
    const std::vector<LabVec_um> r = resamplePath(drawn, 5.0);
    // Arc length 78.54 µm: 15 full steps and a 3.54 µm stub (kept: > spacing / 3).
    ASSERT_EQ(r.size(), 17u);
    for (std::size_t i = 1; i + 1 < r.size(); ++i) {
        // Chord of a 5 µm arc on R = 50: 2 R sin(2.5/50) = 4.9979 µm.
        EXPECT_NEAR((r[i] - r[i - 1]).norm(), 4.9979, 2e-3) << i;
    }
    EXPECT_EQ(r.front(), drawn.front());
    EXPECT_EQ(r.back(), drawn.back());
}

TEST(PathTools, SmoothingRemovesHandJitterAndKeepsTheEnds) {
    const std::vector<LabVec_um> drawn = testing::drawnSCurve(5);
    const std::vector<LabVec_um> ideal = testing::idealSCurve();
    auto rms = [&](const std::vector<LabVec_um>& pts) {
        double s = 0.0;
        for (const LabVec_um& p : pts) {
            const double d = distanceToPath_um(ideal, p);
            s += d * d;
        }
        return std::sqrt(s / pts.size());
    };
    const std::vector<LabVec_um> nodes = preparePath(drawn, 8.0, 3.0);
    // The jitter is 0.3 µm per axis, ~0.3 µm rms off the curve. Averaging over +-3 µm of arc
    // spans ~4 drawn points (1.5 µm apart), which halves it; the curvature pulls the
    // average in a little (R >= 19 µm: h^2 / 6R < 0.1 µm).
    EXPECT_LT(rms(nodes), 0.7 * rms(drawn));
    EXPECT_EQ(nodes.front(), drawn.front());
    EXPECT_EQ(nodes.back(), drawn.back());
    for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
        EXPECT_NEAR((nodes[i] - nodes[i - 1]).norm(), 8.0, 0.2) << i;
    }
}

TEST(PathFollower, NodeByNodeAdvancesWhenCloserThanTheThreshold) {
    PathFollower f;
    const std::vector<LabVec_um> nodes{{0.0, 0.0}, {10.0, 0.0}, {20.0, 0.0}};
    f.setPath(nodes);
    PathAim a = f.update({0.5, 0.0}, PathFollowing::NodeByNode, 2.0, 0.0);
    EXPECT_EQ(a.node_index, 1) << "node 0 is within 2 µm: aim at node 1";
    EXPECT_EQ(a.aim_um, nodes[1]);
    a = f.update({7.0, 1.0}, PathFollowing::NodeByNode, 2.0, 0.0);
    EXPECT_EQ(a.node_index, 1) << "3.2 µm away: not yet";
    EXPECT_NEAR(a.cross_track_um, 1.0, 1e-12);
    a = f.update({9.0, 1.0}, PathFollowing::NodeByNode, 2.0, 0.0);
    EXPECT_EQ(a.node_index, 2);
    EXPECT_FALSE(a.finished);
    a = f.update({19.0, 0.5}, PathFollowing::NodeByNode, 2.0, 0.0);
    EXPECT_TRUE(a.finished);
}

TEST(PathFollower, PurePursuitAimsTheLookAheadBeyondTheProjection) {
    PathFollower f;
    const std::vector<LabVec_um> nodes =
        resamplePath(std::vector<LabVec_um>{{0, 0}, {100, 0}}, 8.0);
    f.setPath(nodes);
    const PathAim a = f.update({10.0, 2.0}, PathFollowing::PurePursuit, 3.0, 5.0);
    EXPECT_NEAR(a.aim_um.x, 15.0, 1e-9);
    EXPECT_NEAR(a.aim_um.y, 0.0, 1e-9);
    EXPECT_NEAR(a.cross_track_um, 2.0, 1e-9);
    EXPECT_FALSE(a.finished);
    // Progress never goes back.
    const PathAim back = f.update({2.0, 0.0}, PathFollowing::PurePursuit, 3.0, 5.0);
    EXPECT_NEAR(back.aim_um.x, 15.0, 1e-9);
    // Walking along: not finished until within the threshold of the last node.
    PathAim end{};
    for (double x = 3.0; x <= 96.0; x += 1.0) {
        end = f.update({x, 0.5}, PathFollowing::PurePursuit, 3.0, 5.0);
        EXPECT_FALSE(end.finished) << x;
    }
    end = f.update({98.0, 0.5}, PathFollowing::PurePursuit, 3.0, 5.0);
    EXPECT_TRUE(end.finished);
    EXPECT_EQ(end.aim_um, nodes.back());
}

TEST(PathFollower, PurePursuitFollowsAFigureEightThroughItsCrossingInOrder) {
    // A figure eight crossing itself at the origin; its first lobe is to the right.
    std::vector<LabVec_um> eight;
    for (int i = 0; i <= 400; ++i) {
        const double u = 2.0 * kPi * i / 400.0;
        eight.push_back({60.0 * std::sin(u), 30.0 * std::sin(u) * std::cos(u)});
    }
    PathFollower f;
    f.setPath(resamplePath(eight, 4.0));
    // Walk along the true curve: the node index must never decrease, also at the crossing.
    int last = 0;
    for (const LabVec_um& p : eight) {
        const PathAim a = f.update(p, PathFollowing::PurePursuit, 3.0, 5.0);
        EXPECT_GE(a.node_index, last);
        last = a.node_index;
        EXPECT_LT(a.cross_track_um, 0.5);
    }
    EXPECT_GE(last, static_cast<int>(f.nodes().size()) - 2);
}

}  // namespace
}  // namespace microsteer::control
