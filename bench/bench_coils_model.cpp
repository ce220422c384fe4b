// Field to currents on the loop thread: the per-iteration cost of FieldCommander::command and
// its parts, and the one-off cost of a calibration fit.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "microsteer/coils/CalibrationFit.h"
#include "microsteer/coils/CurrentLimiter.h"
#include "microsteer/coils/FieldCommander.h"

namespace {

using namespace microsteer;
using namespace microsteer::coils;

void BM_CurrentsFor(benchmark::State& state) {
    const ActuationModel model = ActuationModel::idealHelmholtz(0.5);
    FieldVector_mT b{0.3, -0.2, 0.1};
    for (auto _ : state) {
        benchmark::DoNotOptimize(b);
        benchmark::DoNotOptimize(model.currentsFor(b));
    }
}
BENCHMARK(BM_CurrentsFor);

void BM_CurrentLimiter(benchmark::State& state) {
    const CurrentLimiter limiter(CurrentLimits{}.max_abs_A);
    CoilCurrents_A i{3.0, 3.0, -1.0, -1.0, 0.5, 0.5};  // over the limit: the scaling path
    for (auto _ : state) {
        benchmark::DoNotOptimize(i);
        benchmark::DoNotOptimize(limiter.limit(i));
    }
}
BENCHMARK(BM_CurrentLimiter);

void BM_FieldCommanderCommand(benchmark::State& state) {
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5), CurrentLimits{},
                             CameraToCoilFrame(30.0, false));
    double a = 0.0;
    for (auto _ : state) {
        a += 0.01;
        benchmark::DoNotOptimize(
            commander.command(FieldVector_mT{3.0 * std::cos(a), 3.0 * std::sin(a), 0.2},
                              std::chrono::milliseconds(10)));
    }
}
BENCHMARK(BM_FieldCommanderCommand);

void BM_CalibrationFit(benchmark::State& state) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> current(-2.0, 2.0);
    std::normal_distribution<double> noise(0.0, 0.005);
    const ActuationMatrix_mT_per_A m = ActuationModel::idealHelmholtz(0.5).matrix();
    std::vector<CalibrationRow> rows(static_cast<std::size_t>(state.range(0)));
    for (CalibrationRow& row : rows) {
        for (double& i : row.currents_A)
            i = current(rng);
        const Eigen::Vector3d b =
            m * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(row.currents_A.data());
        row.field_mT = FieldVector_mT{b.x() + noise(rng), b.y() + noise(rng), b.z() + noise(rng)};
    }
    for (auto _ : state)
        benchmark::DoNotOptimize(fitActuationMatrix(rows).ok());
}
BENCHMARK(BM_CalibrationFit)->Arg(50)->Arg(1000);

}  // namespace

BENCHMARK_MAIN();
