// The rolling field rendered by the amplifier (issue 17, the host's part of SET_WAVEFORM): a
// loop in rolling mode on the simulated microscope and the real amplifier emulator over a
// pseudo-terminal sends a waveform once per change (the emulator logs every waveform it
// plays: counted against the frames), records "device" in telemetry, keeps every coil's peak
// within the amplifier's limit, stops the rendering on disarm and on a stalled loop, and falls
// back to one SET_CURRENTS a frame, logged once, against an old amplifier.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "microsteer/pipeline/LockstepRunner.h"
#include "support/ChildProcess.h"
#include "support/EmulatorOnPty.h"

namespace microsteer::pipeline {
namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;
using microsteer::testing::EmulatorOnPty;

PipelineSettings rollingOn(const EmulatorOnPty& emu) {
    PipelineSettings settings;
    settings.coils.spec = emu.coilSpec();
    settings.field.mode = FieldMode::Rolling;
    settings.field.rolling_amplitude_mT = 2.0;  // reached in 0.1 s at 20 mT/s: 3 frames
    settings.field.rolling_frequency_Hz = 1.5;
    return settings;
}

void steps(LockstepRunner& runner, int n) {
    for (int i = 0; i < n; ++i)
        ASSERT_TRUE(runner.step().ok()) << runner.core().message();
}

TEST(DeviceRenderedRolling, OneWaveformPerChangeNotOneCommandPerFrame) {
    EmulatorOnPty emu;
    PipelineSettings settings = rollingOn(emu);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    LockstepRunner runner(std::move(devices.value()), settings);
    steps(runner, 1);
    runner.post(Arm{});
    steps(runner, 30);
    ASSERT_TRUE(runner.core().armed()) << runner.core().message();
    EXPECT_EQ(runner.telemetry().field_rendering, "device");
    EXPECT_TRUE(runner.telemetry().field_on);
    // The amplitude ramp changes the waveform for a few frames, then it stays.
    const std::size_t ramp = emu.countSettled("waveform playing");
    EXPECT_GE(ramp, 1u);
    EXPECT_LE(ramp, 6u);
    steps(runner, 60);  // two seconds of source time, 60 frames: not one more waveform
    EXPECT_EQ(emu.countSettled("waveform playing"), ramp);

    // A new frequency is one new waveform (the amplifier keeps its phase: tested on the pty).
    settings.field.rolling_frequency_Hz = 2.5;
    runner.post(SetFieldMode{settings.field});
    steps(runner, 30);
    EXPECT_EQ(emu.countSettled("waveform playing"), ramp + 1);
    EXPECT_EQ(emu.count("waveform playing: 2500 mHz"), 1u);
    // A new heading turns at 180°/s: a waveform a frame while it turns, then none.
    const std::size_t before_turn = emu.count("waveform playing");
    settings.field.rolling_alpha_deg = 120.0;
    runner.post(SetFieldMode{settings.field});
    steps(runner, 30);
    const std::size_t turned = emu.countSettled("waveform playing") - before_turn;
    EXPECT_GE(turned, 4u);  // 30° at 6° a frame
    EXPECT_LE(turned, 7u);
    EXPECT_EQ(emu.count("refused"), 0u);
    EXPECT_EQ(runner.core().fault(), std::nullopt);

    // Disarm: zeros, the rendering stops on the amplifier.
    const std::size_t before = emu.process().lineCount();
    runner.post(Disarm{});
    steps(runner, 2);
    EXPECT_TRUE(emu.process().waitForLine("waveform stopped", 3s, before));
    EXPECT_EQ(runner.telemetry().field_rendering, "");
    runner.stopCoils();
}

TEST(DeviceRenderedRolling, ALoopThatStopsSteppingEndsTheRenderedField) {
    EmulatorOnPty emu;
    PipelineSettings settings = rollingOn(emu);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    LockstepRunner runner(std::move(devices.value()), settings);
    steps(runner, 1);
    runner.post(Arm{});
    steps(runner, 10);
    ASSERT_EQ(runner.telemetry().field_rendering, "device");
    const std::size_t before = emu.process().lineCount();
    // Nobody steps: no refresh, no heartbeat past the driver's command lifetime (500 ms).
    const auto stopped = emu.process().waitForLine("waveform stopped", 5s, before);
    ASSERT_TRUE(stopped) << "the amplifier still renders a field nobody refreshes";
    EXPECT_TRUE(emu.process().waitForLine("every coil at zero", 3s, before));
    EXPECT_EQ(emu.count("watchdog zeroed"), 0u) << "the host stopped it before the watchdog";
}

TEST(DeviceRenderedRolling, AnAmplifierWithASmallLimitGetsAWaveformScaledToIt) {
    EmulatorOnPty emu({"--max-current", "0.5"});
    PipelineSettings settings = rollingOn(emu);
    settings.field.rolling_amplitude_mT = 20.0;  // far more than 0.5 A makes
    settings.field.rolling_amplitude_rate_mT_s = 1000.0;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    LockstepRunner runner(std::move(devices.value()), settings);
    steps(runner, 1);
    runner.post(Arm{});
    steps(runner, 20);
    ASSERT_TRUE(runner.core().armed()) << runner.core().message();
    EXPECT_EQ(runner.telemetry().field_rendering, "device");
    EXPECT_GE(emu.countSettled("waveform playing"), 1u);
    EXPECT_EQ(emu.count("refused"), 0u) << "the amplifier checks the exact peak too";
    // What the host believes the coils carry now is within the limit, and at it somewhere in
    // the turn (the waveform was scaled, not clipped to nothing).
    double biggest = 0.0;
    for (int i = 0; i < 30; ++i) {
        steps(runner, 1);
        for (const double a : runner.telemetry().currents_commanded_A) {
            EXPECT_LE(std::abs(a), 0.5);
            biggest = std::max(biggest, std::abs(a));
        }
    }
    EXPECT_GT(biggest, 0.3);
    runner.stopCoils();
}

void expectHostSampledFallback(const std::vector<std::string>& emulator_args, std::string_view why,
                               std::string protocol = "v1") {
    EmulatorOnPty emu(emulator_args);
    PipelineSettings settings = rollingOn(emu);
    settings.coils.protocol = std::move(protocol);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    const std::shared_ptr<DeviceEventLog> log = devices->events;
    LockstepRunner runner(std::move(devices.value()), settings);
    steps(runner, 1);
    runner.post(Arm{});
    std::set<std::int64_t> commanded_mA;
    for (int i = 0; i < 30; ++i) {
        steps(runner, 1);
        commanded_mA.insert(std::lround(runner.telemetry().currents_commanded_A[0] * 1000.0));
        // The NACK takes a round trip: the loop may still be waiting for it in the first frames.
        if (i >= 10) {
            ASSERT_EQ(runner.telemetry().field_rendering, "host") << i;
        }
    }
    ASSERT_TRUE(runner.core().armed()) << runner.core().message();
    EXPECT_EQ(runner.core().fault(), std::nullopt);
    // Still rolling: the sampled field changes frame by frame (a staircase, but it turns).
    EXPECT_GT(commanded_mA.size(), 12u);
    EXPECT_EQ(emu.count("waveform playing"), 0u);
    int waveform_events = 0;
    for (const DeviceEvent& e : log->readAfter(0, 1000)) {
        if (e.operation.view() == "waveform") {
            ++waveform_events;
            EXPECT_NE(e.text.view().find(why), std::string_view::npos) << e.text.str();
        }
    }
    EXPECT_EQ(waveform_events, 1) << "one event, not one a frame";
    runner.stopCoils();
}

TEST(DeviceRenderedRolling, AProtocol10AmplifierRollsBySetCurrentsAndTheLogSaysSo) {
    expectHostSampledFallback({"--amplifier-version", "1.0"}, "predates protocol 1.1");
}

TEST(DeviceRenderedRolling, ANackUnknownTypeFallsBackToSetCurrentsForTheSession) {
    expectHostSampledFallback({"--waveform-unknown", "yes"}, "NACK unknown type");
}

// The lab's main_new_arduino renders the roll from its own slots: "device" in telemetry, and one
// command per change of the waveform (the emulator logs each command whose slots changed), not
// one a frame.
TEST(DeviceRenderedRolling, TheLabFirmwareRollsFromItsOwnSlotsNotFromAStaircase) {
    EmulatorOnPty emu({"--protocol", "serialtransfer", "--log-slots", "yes"});
    PipelineSettings settings = rollingOn(emu);
    settings.coils.protocol = "serialtransfer";
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    LockstepRunner runner(std::move(devices.value()), settings);
    steps(runner, 1);
    runner.post(Arm{});
    steps(runner, 30);
    ASSERT_TRUE(runner.core().armed()) << runner.core().message();
    EXPECT_EQ(runner.telemetry().field_rendering, "device");
    EXPECT_TRUE(runner.telemetry().field_on);
    const std::size_t ramp = emu.countSettled("slots:");  // zeros, then the amplitude ramp
    EXPECT_GE(ramp, 2u);
    EXPECT_LE(ramp, 8u);
    steps(runner, 60);
    EXPECT_EQ(emu.countSettled("slots:"), ramp);
    runner.stopCoils();
}

// main2's rolling field has amplitude 1 (full scale): at the default limits (2 A of 5 A) it
// cannot render the roll, so the loop samples it, and says why once.
TEST(DeviceRenderedRolling, Main2AtTheDefaultLimitsRollsBySampledCommandsAndTheLogSaysSo) {
    expectHostSampledFallback({"--protocol", "serialtransfer-main2"}, "amplitude 1",
                              "serialtransfer-main2");
}

}  // namespace
}  // namespace microsteer::pipeline
