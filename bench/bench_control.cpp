// The controller's share of the loop latency: one update per frame must cost microseconds,
// and a (rare) replan well under a frame.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "microsteer/control/PathPlanner.h"
#include "microsteer/control/SteeringController.h"

namespace {

using microsteer::LabVec_um;
using namespace microsteer::control;

std::vector<LabVec_um> sCurve() {
    std::vector<LabVec_um> p;
    for (double x = 0.0; x <= 150.0; x += 0.5) {
        p.push_back({x, 25.0 * std::sin(2.0 * 3.14159265358979 * x / 150.0)});
    }
    return p;
}

// The robot moves along the path at 8 µm/s; the controller sees one position per frame.
void BM_UpdateFollowingPath(benchmark::State& state) {
    ControllerSettings s = ControllerSettings::forMode(
        state.range(0) == 0 ? ControllerMode::Adaptive : ControllerMode::Paper);
    SteeringController c(s);
    const std::vector<LabVec_um> path = sCurve();
    c.setGoal(Goal{std::nullopt, path});
    std::size_t i = 0;
    double t = 0.0;
    for (auto _ : state) {
        ControlInput in;
        in.time_s = t;
        in.robot_position_um = path[i % path.size()];
        in.robot_valid = true;
        benchmark::DoNotOptimize(c.update(in));
        t += 1.0 / 30.0;
        i += 1;
        if (i % path.size() == 0) {
            c.setGoal(Goal{std::nullopt, path});
        }
    }
    state.SetLabel(state.range(0) == 0 ? "adaptive" : "paper");
}
BENCHMARK(BM_UpdateFollowingPath)->Arg(0)->Arg(1);

// A* around a 60 µm wall of beads, 100 µm start to goal.
void BM_PlanAroundWall(benchmark::State& state) {
    std::vector<LabVec_um> wall;
    for (double y = -30.0; y <= 30.0; y += 2.0) {
        wall.push_back({50.0, y});
    }
    PathPlanner planner;
    std::vector<LabVec_um> out;
    out.reserve(4096);
    for (auto _ : state) {
        benchmark::DoNotOptimize(planner.plan({0, 0}, {100, 0}, wall, 8.0, out));
    }
}
BENCHMARK(BM_PlanAroundWall)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
