// Arming never blocks the loop thread (issue 14.5): the threaded loop, on the simulated
// microscope in real time and the amplifier emulator over a pseudo-terminal with an amplifier
// that acts on ARM only a second after it came (--arm-delay 1), keeps processing frames while
// the arm request is pending, with the field at zero on the wire until the ARM is
// acknowledged, and is armed and steering afterwards. A Disarm while the request is pending
// cancels it: the amplifier never arms. (With the arm() that blocked, the loop thread sat in
// the Arm command for that second: no frame while arming.)

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "microsteer/pipeline/ClosedLoop.h"
#include "support/ChildProcess.h"
#include "support/EmulatorOnPty.h"

namespace microsteer::pipeline {
namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;
using microsteer::testing::EmulatorOnPty;

// What the loop thread did while the arm request was out, counted in its frame observer.
struct ArmingWatch {
    std::atomic<int> frames_arming{0};
    std::atomic<int> frames_arming_with_current{0};
    std::atomic<int> frames_field_on{0};
};

PipelineSettings realTimeOn(const EmulatorOnPty& emu) {
    PipelineSettings settings;
    settings.simulation.realtime = true;  // paced at 30 fps, the threaded loop as in the app
    settings.simulation.seed = 3;
    settings.coils.spec = emu.coilSpec();
    return settings;
}

bool anyCurrent(const CoilCurrents_A& c) {
    for (double v : c) {
        if (std::abs(v) > 0.0)
            return true;
    }
    return false;
}

std::unique_ptr<ClosedLoop> startedLoop(const PipelineSettings& settings, ArmingWatch& watch,
                                        std::vector<LoopCommand> commands) {
    Result<Devices> devices = openDevices(settings);
    if (!devices.ok()) {
        ADD_FAILURE() << devices.error().message;
        return nullptr;
    }
    auto loop = std::make_unique<ClosedLoop>(std::move(devices.value()), settings);
    loop->setFrameObserver([&watch](const std::shared_ptr<const LoopSnapshot>& s) {
        if (s->telemetry.field_off_reason == FieldOffReason::Arming) {
            ++watch.frames_arming;
            if (anyCurrent(s->telemetry.currents_commanded_A))
                ++watch.frames_arming_with_current;
        }
        if (s->telemetry.field_on)
            ++watch.frames_field_on;
    });
    for (LoopCommand& c : commands)
        EXPECT_TRUE(loop->post(std::move(c)).ok());
    loop->start();
    return loop;
}

bool waitFor(const ClosedLoop& loop, auto condition, std::chrono::seconds limit = 20s) {
    const SteadyTime give_up = SteadyClock::now() + limit;
    while (SteadyClock::now() < give_up) {
        const auto s = loop.latestSnapshot();
        if (s && condition(*s))
            return true;
        std::this_thread::sleep_for(5ms);
    }
    return false;
}

TEST(SlowAmplifierArm, TheLoopSteersOnWithTheFieldOffUntilTheAmplifierConfirms) {
    EmulatorOnPty emu({"--arm-delay", "1"});
    const PipelineSettings settings = realTimeOn(emu);
    const ImageToLab image_to_lab = settings.simulation.imageToLab();
    ArmingWatch watch;
    // The simulated robot starts in the middle of the view; a target 60 um to its right.
    const PixelVec middle_px{639.5, 511.5};
    std::unique_ptr<ClosedLoop> loop =
        startedLoop(settings, watch,
                    {SelectRobotAt{middle_px},
                     SetTarget{image_to_lab.toLab(middle_px) + LabVec_um{60.0, 0.0}}, Arm{}});
    ASSERT_TRUE(loop);
    ASSERT_TRUE(waitFor(*loop, [](const LoopSnapshot& s) { return s.telemetry.field_on; }))
        << loop->latestSnapshot()->message;
    // Some more frames with the field on: the loop steers, armed.
    const int on_then = watch.frames_field_on.load();
    EXPECT_TRUE(waitFor(
        *loop, [&](const LoopSnapshot&) { return watch.frames_field_on.load() >= on_then + 10; }));
    const std::shared_ptr<const LoopSnapshot> last = loop->latestSnapshot();
    loop->stop();

    std::printf("frames processed while arming: %d\n", watch.frames_arming.load());
    // The loop thread went on while the amplifier took its second (30 frames at 30 fps; a
    // loaded machine may deliver fewer, never none), with zeros commanded.
    EXPECT_GT(watch.frames_arming.load(), 0);
    EXPECT_EQ(watch.frames_arming_with_current.load(), 0);
    EXPECT_TRUE(last->telemetry.armed);
    EXPECT_EQ(last->fault, std::nullopt) << last->fault->message;
    // On the wire: the ARM was held, then acted on; no coil carried current before that.
    const std::optional<std::size_t> held = emu.lineOf("ARM held for 1000.0 ms");
    const std::optional<std::size_t> armed = emu.lineOf("] armed");
    const std::optional<std::size_t> energised = emu.lineOf("coils energised");
    ASSERT_TRUE(held && armed && energised) << "the emulator's log lacks held/armed/energised";
    EXPECT_LT(*held, *armed);
    EXPECT_LT(*armed, *energised);
    const std::optional<double> held_s = microsteer::testing::logTime(emu.process().lines()[*held]);
    const std::optional<double> armed_s =
        microsteer::testing::logTime(emu.process().lines()[*armed]);
    ASSERT_TRUE(held_s && armed_s);
    EXPECT_GE(*armed_s - *held_s, 0.999);  // the emulator's own clock: its delay, not our speed
}

TEST(SlowAmplifierArm, ADisarmWhileTheArmIsPendingCancelsIt) {
    EmulatorOnPty emu({"--arm-delay", "1"});
    const PipelineSettings settings = realTimeOn(emu);
    ArmingWatch watch;
    std::unique_ptr<ClosedLoop> loop = startedLoop(settings, watch, {Arm{}});
    ASSERT_TRUE(loop);
    ASSERT_TRUE(waitFor(*loop, [](const LoopSnapshot& s) {
        return s.telemetry.field_off_reason == FieldOffReason::Arming;
    }));
    ASSERT_TRUE(emu.process().waitForLine("ARM held", 5s));  // the ARM is on the wire
    ASSERT_TRUE(loop->post(Disarm{}).ok());
    ASSERT_TRUE(waitFor(*loop, [](const LoopSnapshot& s) {
        return s.telemetry.field_off_reason == FieldOffReason::NotArmed;
    }));
    ASSERT_TRUE(emu.process().waitForLine("ARM cancelled by DISARM", 5s));
    // Past the amplifier's delay and the driver's resends: it stays disarmed.
    std::this_thread::sleep_for(1500ms);
    const std::shared_ptr<const LoopSnapshot> last = loop->latestSnapshot();
    loop->stop();
    EXPECT_FALSE(last->telemetry.armed);
    EXPECT_FALSE(last->coils.armed);
    EXPECT_EQ(watch.frames_field_on.load(), 0);
    EXPECT_FALSE(emu.lineOf("] armed")) << "the amplifier armed after the Disarm";
}

}  // namespace
}  // namespace microsteer::pipeline
