// Simulator speed: rendering one default frame must cost <= 5 ms on one core, so the
// simulated microscope is never the bottleneck of a closed loop.

#include <benchmark/benchmark.h>

#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulatedRig.h"

namespace {

using microsteer::sim::BrightFieldRenderer;
using microsteer::sim::SimulationSettings;

// Render only: the default scene (robot + 6 distractors) into a reused buffer.
void BM_RenderDefaultFrame(benchmark::State& state) {
    const SimulationSettings settings;
    microsteer::sim::World world(settings);
    BrightFieldRenderer renderer(settings);
    const microsteer::GroundTruth truth = world.groundTruth();
    cv::Mat out;
    for (auto _ : state) {
        renderer.render(truth, out);
        benchmark::DoNotOptimize(out.data);
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderDefaultFrame)->Unit(benchmark::kMillisecond);

// Render with debris and noise off, to show what the noise pass costs.
void BM_RenderNoiseFree(benchmark::State& state) {
    SimulationSettings settings;
    settings.noise_scale = 0.0;
    microsteer::sim::World world(settings);
    BrightFieldRenderer renderer(settings);
    const microsteer::GroundTruth truth = world.groundTruth();
    cv::Mat out;
    for (auto _ : state) {
        renderer.render(truth, out);
        benchmark::DoNotOptimize(out.data);
    }
}
BENCHMARK(BM_RenderNoiseFree)->Unit(benchmark::kMillisecond);

// World stepping: one frame period (1/30 s = 66 internal steps) of the default scene.
void BM_WorldAdvanceOneFrame(benchmark::State& state) {
    const SimulationSettings settings;
    microsteer::sim::World world(settings);
    for (auto _ : state) {
        world.advance(1.0 / settings.fps);
    }
}
BENCHMARK(BM_WorldAdvanceOneFrame)->Unit(benchmark::kMicrosecond);

// The whole grab(): advance + ground truth + render + frame, with pooled buffers.
void BM_SimulatedMicroscopeGrab(benchmark::State& state) {
    auto rig = microsteer::sim::makeSimulatedRig(SimulationSettings{});
    for (auto _ : state) {
        auto frame = rig.camera->grab(std::chrono::milliseconds(100));
        benchmark::DoNotOptimize(frame);
    }
}
BENCHMARK(BM_SimulatedMicroscopeGrab)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
