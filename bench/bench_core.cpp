// The device event log (core/DeviceEventLog.h): what a loop-thread append costs, what a
// reader pays per event, and a poll with nothing new (the window's and the recorder's case).

#include <benchmark/benchmark.h>

#include <vector>

#include "microsteer/core/DeviceEventLog.h"

namespace {

using microsteer::DeviceEvent;
using microsteer::DeviceEventLog;
using microsteer::EventSeverity;

constexpr const char* kText =
    "coil fault, coils stopped: the amplifier refused a current command (not armed) [flags "
    "0x20 (protocol error)]";

void BM_EventLogAppend(benchmark::State& state) {
    DeviceEventLog log;
    for (auto _ : state)
        benchmark::DoNotOptimize(
            log.append("coils: tty:/dev/pts/0", "fault", EventSeverity::Fault, kText));
}
BENCHMARK(BM_EventLogAppend);

void BM_EventLogRead256(benchmark::State& state) {
    DeviceEventLog log;
    for (int i = 0; i < 4096; ++i)
        log.append("coils: tty:/dev/pts/0", "fault", EventSeverity::Fault, kText);
    std::vector<DeviceEvent> buffer(256);
    for (auto _ : state) {
        const auto r = log.readAfter(log.lastSequence() - 256, buffer);
        benchmark::DoNotOptimize(r.count);
    }
    state.SetItemsProcessed(state.iterations() * 256);
}
BENCHMARK(BM_EventLogRead256);

void BM_EventLogPollNothingNew(benchmark::State& state) {
    DeviceEventLog log;
    log.append("loop", "start", EventSeverity::Info, "");
    for (auto _ : state)
        benchmark::DoNotOptimize(log.lastSequence());
}
BENCHMARK(BM_EventLogPollNothingNew);

}  // namespace

BENCHMARK_MAIN();
