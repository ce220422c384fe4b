// The host's side of SET_WAVEFORM: AmplifierDriver::applyWaveform against the real
// microsteer-amp-emulator over a real pseudo-terminal. The driver sends a waveform once per
// change (the emulator logs each one it plays: counted), the emulator turns the field itself
// between the host's refreshes, a new frequency continues the phase, an old amplifier makes
// the driver refuse waveforms (at HELLO, or after its NACK unknown type), every stop ends
// the rendering, and the open/shorted-coil check judges the measured currents against what is
// being rendered. No assertion on the host's timing: bounds scale with the times measured.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "microsteer/coils/AmplifierDriver.h"
#include "microsteer/coils/OpenAmplifier.h"
#include "support/ChildProcess.h"

namespace {

using namespace std::chrono_literals;
using microsteer::CoilWaveform_A;
using microsteer::coils::AmplifierDriver;
using microsteer::coils::AmplifierSpec;
using microsteer::coils::CoilFault;
using microsteer::coils::CoilStatus;
using microsteer::testing::ChildProcess;
using Clock = std::chrono::steady_clock;

struct Emulator {
    std::unique_ptr<ChildProcess> process;
    std::string pty;
    std::size_t count(std::string_view needle) const {
        std::size_t n = 0;
        for (const std::string& line : process->lines())
            n += line.find(needle) != std::string::npos ? 1 : 0;
        return n;
    }
};

Emulator startEmulator(std::vector<std::string> args) {
    Emulator e;
    e.process = std::make_unique<ChildProcess>(MICROSTEER_EMULATOR_EXE, args);
    if (e.process->waitForLine("/dev/", 10s))
        e.pty = e.process->lines().front();
    return e;
}

std::unique_ptr<AmplifierDriver> open(const std::string& pty,
                                      std::chrono::milliseconds lifetime = 2s) {
    AmplifierSpec spec;
    spec.device = "tty:" + pty;
    spec.connect_timeout = 10s;  // generous: the machine is shared
    spec.options.command_lifetime = lifetime;
    auto d = microsteer::coils::openAmplifierDriver(spec);
    EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
    return d.ok() ? std::move(d.value()) : nullptr;
}

// 1 A on +x as cos, 1 A on +y as sin: the measured (x, y) goes round a circle counter-clockwise.
CoilWaveform_A circle(double f_Hz) {
    CoilWaveform_A w;
    w.frequency_Hz = f_Hz;
    w.cos_A[0] = 1.0;
    w.sin_A[2] = 1.0;
    return w;
}

struct Sample {
    Clock::time_point asked, answered;
    double angle_rad{0.0};
    double radius_A{0.0};
};

// Refreshes `w` every `frame` (as a loop at that frame rate would) and takes STATUS round
// trips in between, for `duration`.
std::vector<Sample> follow(AmplifierDriver& d, const CoilWaveform_A& w, Clock::duration duration,
                           std::chrono::milliseconds frame = 33ms) {
    std::vector<Sample> samples;
    const auto until = Clock::now() + duration;
    auto next_frame = Clock::now();
    while (Clock::now() < until) {
        if (Clock::now() >= next_frame) {
            EXPECT_TRUE(d.applyWaveform(w).ok());
            next_frame += frame;
        }
        Sample s;
        s.asked = Clock::now();
        const auto status = d.queryStatus(1s);
        s.answered = Clock::now();
        if (!status.ok())
            continue;
        const double x = status->measured_A[0];
        const double y = status->measured_A[2];
        s.angle_rad = std::atan2(y, x);
        s.radius_A = std::hypot(x, y);
        samples.push_back(s);
        std::this_thread::sleep_for(5ms);
    }
    return samples;
}

// Every step forward, and no further than the rotation at up to `max_f_Hz` can go between the
// request of one sample and the reply of the next (plus noise): no jump, no restart at θ = 0.
void expectSmoothRotation(const std::vector<Sample>& samples, double max_f_Hz) {
    for (std::size_t i = 1; i < samples.size(); ++i) {
        if (samples[i - 1].radius_A < 0.9 || samples[i].radius_A < 0.9)
            continue;  // the first slew from zero
        EXPECT_NEAR(samples[i].radius_A, 1.0, 0.05) << i;
        const double step =
            std::remainder(samples[i].angle_rad - samples[i - 1].angle_rad, 2.0 * M_PI);
        const double window_s =
            std::chrono::duration<double>(samples[i].answered - samples[i - 1].asked).count();
        EXPECT_GT(step, -0.05) << i;
        EXPECT_LT(step, 2.0 * M_PI * max_f_Hz * window_s + 0.05) << i;
    }
}

TEST(WaveformDriverPty, OneSetWaveformAndTheEmulatorTurnsTheFieldBetweenRefreshes) {
    Emulator emu = startEmulator({});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const std::vector<Sample> samples = follow(*d, circle(1.0), 1500ms);
    ASSERT_GE(samples.size(), 20u);
    expectSmoothRotation(samples, 1.0);
    // Some 45 refreshes, one waveform on the wire: the same waveform is not sent again.
    EXPECT_EQ(emu.count("waveform playing"), 1u);
    // Judged against what is rendered, a 1 A rotation is no open or shorted coil (against its
    // static bias of 0 A it would be, 1 A off by more than 0.25 A + 10 %).
    const CoilStatus s = d->status();
    EXPECT_TRUE(s.armed) << s.message;
    EXPECT_EQ(s.fault_flags, 0u) << s.message;
}

TEST(WaveformDriverPty, ANewFrequencyContinuesThePhase) {
    Emulator emu = startEmulator({});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    std::vector<Sample> samples = follow(*d, circle(1.0), 700ms);
    const std::vector<Sample> faster = follow(*d, circle(2.5), 700ms);
    samples.insert(samples.end(), faster.begin(), faster.end());
    expectSmoothRotation(samples, 2.5);
    EXPECT_EQ(emu.count("waveform playing"), 2u);
    EXPECT_EQ(emu.count("waveform playing: 2500 mHz"), 1u);
    EXPECT_EQ(d->status().fault_flags, 0u) << d->status().message;
}

TEST(WaveformDriverPty, AProtocol10AmplifierGetsNoWaveform) {
    Emulator emu = startEmulator({"--amplifier-version", "1.0"});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const auto r = d->applyWaveform(circle(1.0));
    ASSERT_FALSE(r.ok());
    EXPECT_FALSE(d->rendersWaveforms());
    EXPECT_NE(r.error().message.find("1.1"), std::string::npos) << r.error().message;
    EXPECT_TRUE(d->apply({0.5, 0, 0, 0, 0, 0}).ok());
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(emu.count("SET_WAVEFORM"), 0u);
    EXPECT_TRUE(d->status().armed);
}

TEST(WaveformDriverPty, ANackUnknownTypeEndsWaveformsForTheSessionWithoutAFault) {
    Emulator emu = startEmulator({"--waveform-unknown", "yes"});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    EXPECT_TRUE(d->rendersWaveforms());
    ASSERT_TRUE(d->applyWaveform(circle(1.0)).ok());  // HELLO said 1.1: it goes out
    ASSERT_TRUE(emu.process->waitForLine("SET_WAVEFORM refused: unknown type", 5s));
    microsteer::Result<void> r;
    const auto until = Clock::now() + 5s;
    do {
        r = d->applyWaveform(circle(1.0));
        std::this_thread::sleep_for(10ms);
    } while (r.ok() && Clock::now() < until);
    ASSERT_FALSE(r.ok());
    EXPECT_FALSE(d->rendersWaveforms());
    EXPECT_NE(r.error().message.find("unknown type"), std::string::npos) << r.error().message;
    EXPECT_EQ(emu.count("SET_WAVEFORM refused"), 1u);
    // Still armed, no fault: the loop goes on with SET_CURRENTS.
    EXPECT_TRUE(d->status().armed) << d->status().message;
    EXPECT_EQ(d->status().fault_flags, 0u);
    EXPECT_TRUE(d->apply({0.5, 0, 0, 0, 0, 0}).ok());
}

TEST(WaveformDriverPty, SafeStopEndsTheRenderingWithZeros) {
    Emulator emu = startEmulator({});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    (void)follow(*d, circle(1.0), 300ms);
    const std::size_t before = emu.process->lineCount();
    d->safeStop();
    EXPECT_TRUE(emu.process->waitForLine("waveform stopped", 3s, before));
    EXPECT_TRUE(emu.process->waitForLine("every coil at zero", 3s, before));
    const auto s = d->queryStatus(1s);
    ASSERT_TRUE(s.ok());
    for (const double a : s->measured_A)
        EXPECT_LT(std::abs(a), 0.02) << "noise only";
}

TEST(WaveformDriverPty, AWaveformNotRefreshedIsStaleAndStopped) {
    Emulator emu = startEmulator({});
    auto d = open(emu.pty, 300ms);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    ASSERT_TRUE(d->applyWaveform(circle(1.0)).ok());
    // No refresh: the heartbeats stop with the command's lifetime, zeros and DISARM go out.
    EXPECT_TRUE(emu.process->waitForLine("waveform stopped", 5s));
    const auto until = Clock::now() + 5s;
    while (d->status().armed && Clock::now() < until)
        std::this_thread::sleep_for(10ms);
    const CoilStatus s = d->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::StaleCommand), 0u) << s.message;
    EXPECT_EQ(emu.count("watchdog zeroed"), 0u) << "the host stopped it, not the watchdog";
}

TEST(WaveformDriverPty, AnAmplifierFaultStopsTheRenderingAndTheDriver) {
    Emulator emu = startEmulator({"--overcurrent-at", "0.5", "--fault-clock", "arm"});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const auto until = Clock::now() + 8s;
    while (d->status().armed && Clock::now() < until) {
        (void)d->applyWaveform(circle(1.0));
        std::this_thread::sleep_for(20ms);
    }
    EXPECT_TRUE(emu.process->waitForLine("waveform stopped", 3s));
    const CoilStatus s = d->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::Overcurrent), 0u) << s.message;
    EXPECT_FALSE(d->applyWaveform(circle(1.0)).ok()) << "refused until armed again";
}

TEST(WaveformDriverPty, AnOpenCoilIsFoundWhileAWaveformPlays) {
    Emulator emu = startEmulator({"--open-coil-at", "1.0", "--fault-clock", "arm"});
    auto d = open(emu.pty);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const auto until = Clock::now() + 8s;
    while (d->status().armed && Clock::now() < until) {
        (void)d->applyWaveform(circle(1.0));
        std::this_thread::sleep_for(20ms);
    }
    const CoilStatus s = d->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::OpenOrShortedCoil), 0u)
        << s.message;
    EXPECT_NE(s.message.find("coil 1"), std::string::npos) << s.message;
}

}  // namespace
