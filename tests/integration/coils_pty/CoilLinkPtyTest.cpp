// The amplifier driver talking to the real microsteer-amp-emulator over a real pseudo-terminal,
// with the emulator's fault injection. Timeouts here are generous (a loaded 2-core machine);
// the one timing assertion (watchdog within 200 ms) is measured on the emulator's own clock.

#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>

#include "microsteer/coils/OpenAmplifier.h"
#include "support/ChildProcess.h"

namespace {

using namespace std::chrono_literals;
using microsteer::CoilCurrents_A;
using microsteer::ErrorCategory;
using microsteer::coils::AmplifierDriver;
using microsteer::coils::AmplifierSpec;
using microsteer::coils::CoilFault;
using microsteer::coils::WireProtocol;
using microsteer::testing::ChildProcess;

std::uint32_t bit(CoilFault f) {
    return static_cast<std::uint32_t>(f);
}

struct Emulator {
    std::unique_ptr<ChildProcess> process;
    std::string pty;
};

Emulator startEmulator(std::vector<std::string> args) {
    Emulator e;
    e.process = std::make_unique<ChildProcess>(MICROSTEER_EMULATOR_EXE, args);
    const auto lines = e.process->waitForLine("/dev/", 10s);
    if (lines)
        e.pty = e.process->lines().front();
    return e;
}

std::unique_ptr<AmplifierDriver> open(const std::string& pty, WireProtocol protocol) {
    AmplifierSpec spec;
    spec.device = "tty:" + pty;
    spec.protocol = protocol;
    spec.connect_timeout = 10s;  // generous: the machine is shared
    // stream() stops commanding while it waits up to 500 ms for a lost STATUS reply: longer
    // than the default 500 ms command lifetime, which these tests are not about.
    spec.options.command_lifetime = 5s;
    auto d = microsteer::coils::openAmplifierDriver(spec);
    EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
    return d.ok() ? std::move(d.value()) : nullptr;
}

CoilCurrents_A pattern(int k) {
    const double i = 1.0 + 0.3 * std::sin(k * 0.06);
    return {i, -i, 0.5, -0.5, 0.25, -0.25};
}

// Streams at 100 Hz for `duration`, querying a status every 10th step; returns the number of
// successful round trips.
int stream(AmplifierDriver& d, std::chrono::milliseconds duration, bool expect_ok = true) {
    int round_trips = 0;
    const int steps = static_cast<int>(duration / 10ms);
    for (int k = 0; k < steps; ++k) {
        const auto r = d.apply(pattern(k));
        if (expect_ok) {
            EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
        }
        if (k % 10 == 9 && d.queryStatus(500ms).ok())
            ++round_trips;
        std::this_thread::sleep_for(10ms);
    }
    return round_trips;
}

// Polls `pred` on the driver's status for up to `timeout`.
template <class Pred>
bool eventually(const AmplifierDriver& d, std::chrono::milliseconds timeout, Pred pred) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (pred(d.status()))
            return true;
        std::this_thread::sleep_for(5ms);
    }
    return pred(d.status());
}

class CoilLinkPty : public ::testing::TestWithParam<WireProtocol> {
  protected:
    std::vector<std::string> args(std::vector<std::string> extra) const {
        std::vector<std::string> a{"--protocol",
                                   GetParam() == WireProtocol::V1 ? "v1" : "serialtransfer"};
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    }
};

TEST_P(CoilLinkPty, HandshakeConnects) {
    Emulator emu = startEmulator(args({}));
    ASSERT_FALSE(emu.pty.empty());
    auto d = open(emu.pty, GetParam());
    ASSERT_TRUE(d);
    const auto s = d->status();
    EXPECT_TRUE(s.connected);
    EXPECT_FALSE(s.armed);
    if (GetParam() == WireProtocol::V1) {
        ASSERT_TRUE(d->firmware().has_value());
        EXPECT_EQ(d->firmware()->firmware_name, "microsteer-emu");
        EXPECT_DOUBLE_EQ(d->limits_A()[0], 5.0);
    }
    EXPECT_TRUE(emu.process->waitForLine("connected", 5s));
    // Disarmed: currents are refused, never sent.
    EXPECT_EQ(d->apply(pattern(0)).error().category, ErrorCategory::InvalidArgument);
}

TEST_P(CoilLinkPty, ArmAndStreamAt100HzWithStatusRoundTrips) {
    Emulator emu = startEmulator(args({}));
    auto d = open(emu.pty, GetParam());
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const int round_trips = stream(*d, 2000ms);
    // 20 round trips requested; a loaded machine may lose none (no corruption injected).
    EXPECT_EQ(round_trips, 20);
    const auto s = d->queryStatus(1s);
    ASSERT_TRUE(s.ok());
    EXPECT_TRUE(s->armed);
    EXPECT_EQ(s->fault_flags, 0u) << s->message;
    EXPECT_EQ(s->errors_counted, 0u);
    // The emulator slews at 100 A/s and adds 2 mA noise; 50 ms after the last command the
    // measurement must sit on it (0.05 A leaves room for the noise and the 1 mA wire step).
    std::this_thread::sleep_for(50ms);
    const auto last = d->queryStatus(1s);
    ASSERT_TRUE(last.ok());
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_NEAR(last->measured_A[i], last->commanded_A[i], 0.05) << "coil " << i + 1;
    }
    EXPECT_TRUE(emu.process->waitForLine("energised", 2s));
    d->safeStop();
    EXPECT_TRUE(emu.process->waitForLine("every coil at zero", 3s));
}

TEST_P(CoilLinkPty, CorruptBytesAreCountedAndTheLinkRecovers) {
    Emulator emu = startEmulator(args({"--corrupt-rate", "0.01", "--seed", "7"}));
    auto d = open(emu.pty, GetParam());
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    stream(*d, 1500ms);
    const auto s = d->status();
    EXPECT_GT(s.errors_counted, 0u);  // 1 % of bytes flipped: errors must show
    EXPECT_TRUE(s.armed) << s.message;
    EXPECT_EQ(s.fault_flags & bit(CoilFault::LinkLost), 0u) << s.message;
    // Recovered: a status round trip still succeeds (a few tries: a reply may be corrupted).
    bool ok = false;
    for (int i = 0; i < 10 && !ok; ++i)
        ok = d->queryStatus(300ms).ok();
    EXPECT_TRUE(ok);
}

TEST_P(CoilLinkPty, EmulatorStallMakesTheHostTimeOutAndSafeStop) {
    Emulator emu = startEmulator(args({"--stall-after", "1.0"}));
    auto d = open(emu.pty, GetParam());
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const auto deadline = std::chrono::steady_clock::now() + 8s;
    int k = 0;
    while (d->status().armed && std::chrono::steady_clock::now() < deadline) {
        (void)d->apply(pattern(k++));
        std::this_thread::sleep_for(10ms);
    }
    const auto s = d->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & bit(CoilFault::LinkLost), 0u);
    // v1 answers each request; main_new_arduino streams its status every 20 ms on its own.
    const char* why =
        GetParam() == WireProtocol::V1 ? "stopped answering" : "no status from the firmware";
    EXPECT_NE(s.message.find(why), std::string::npos) << s.message;
    EXPECT_TRUE(s.commanded_A == CoilCurrents_A{});
    EXPECT_FALSE(d->apply(pattern(0)).ok());  // re-arming is explicit
    EXPECT_TRUE(emu.process->waitForLine("stalled", 1s));
}

TEST_P(CoilLinkPty, PtyClosedIsReportedAsDisconnected) {
    Emulator emu = startEmulator(args({"--disconnect-after", "1.0"}));
    auto d = open(emu.pty, GetParam());
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    const auto deadline = std::chrono::steady_clock::now() + 8s;
    int k = 0;
    while (d->status().connected && std::chrono::steady_clock::now() < deadline) {
        (void)d->apply(pattern(k++));
        std::this_thread::sleep_for(10ms);
    }
    const auto s = d->status();
    EXPECT_FALSE(s.connected);
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & bit(CoilFault::LinkLost), 0u);
    EXPECT_NE(s.message.find("disconnected"), std::string::npos) << s.message;
    EXPECT_FALSE(d->apply(pattern(0)).ok());
    EXPECT_EQ(d->arm().error().category, ErrorCategory::Disconnected);
    const auto t0 = std::chrono::steady_clock::now();
    d.reset();  // no hang on a dead port
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
}

INSTANTIATE_TEST_SUITE_P(BothProtocols, CoilLinkPty,
                         ::testing::Values(WireProtocol::V1, WireProtocol::SerialTransfer),
                         [](const auto& info) {
                             return std::string(info.param == WireProtocol::V1 ? "V1"
                                                                               : "SerialTransfer");
                         });

// v1 only: the amplifier's own watchdog. The host is a separate process killed with SIGKILL,
// so nothing on the host side can send a last zero.
TEST(CoilLinkPtyV1, HostKilledEmulatorWatchdogZeroesWithin200ms) {
    Emulator emu = startEmulator({"--protocol", "v1"});
    ASSERT_FALSE(emu.pty.empty());
    ChildProcess host(MICROSTEER_PTY_HOST_EXE, {"tty:" + emu.pty, "v1"});
    ASSERT_TRUE(host.waitForLine("streaming", 10s));
    ASSERT_TRUE(emu.process->waitForLine("energised", 5s));
    std::this_thread::sleep_for(300ms);
    const std::size_t before_kill = emu.process->lineCount();
    host.signal(SIGKILL);
    ASSERT_TRUE(host.wait(5s).has_value());
    const auto line = emu.process->waitForLine("watchdog zeroed", 5s, before_kill);
    ASSERT_TRUE(line) << "the emulator never zeroed the coils";
    const auto at = line->find("silent_us=");
    ASSERT_NE(at, std::string::npos);
    const long silent_us = std::stol(line->substr(at + 10));
    // The watchdog period is 200 ms; the emulator ticks every 1 ms. Measured on its own clock:
    // it must not fire early and must fire within one tick plus 30 ms of scheduling slack.
    EXPECT_GE(silent_us, 200000);
    EXPECT_LE(silent_us, 231000);
    EXPECT_TRUE(emu.process->waitForLine("every coil at zero", 1s, before_kill));
}

// SerialTransfer has no watchdog: killing the host leaves the coils energised. This test
// documents that hazard (and is why the host sends zeros on every stop).
TEST(CoilLinkPtySerialTransfer, HostKilledLeavesCoilsEnergisedBecauseTheFirmwareHasNoWatchdog) {
    Emulator emu = startEmulator({"--protocol", "serialtransfer"});
    ChildProcess host(MICROSTEER_PTY_HOST_EXE, {"tty:" + emu.pty, "serialtransfer"});
    ASSERT_TRUE(host.waitForLine("streaming", 10s));
    ASSERT_TRUE(emu.process->waitForLine("energised", 5s));
    const std::size_t before_kill = emu.process->lineCount();
    host.signal(SIGKILL);
    ASSERT_TRUE(host.wait(5s).has_value());
    EXPECT_FALSE(emu.process->waitForLine("every coil at zero", 600ms, before_kill));
}

TEST(CoilLinkPtyV1, AmplifierOvercurrentFaultSafeStopsTheHost) {
    Emulator emu = startEmulator({"--overcurrent-at", "1.0"});
    auto d = open(emu.pty, WireProtocol::V1);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    ASSERT_TRUE(eventually(*d, 6s, [&](const microsteer::coils::CoilStatus& s) {
        (void)d->apply(pattern(0));
        return !s.armed;
    }));
    // The host may learn of it from a NACK (not armed) before the next STATUS names the
    // overcurrent; the amplifier's flags reach the status within a few status periods.
    EXPECT_TRUE(eventually(*d, 2s, [](const microsteer::coils::CoilStatus& s) {
        return (s.fault_flags & bit(CoilFault::Overcurrent)) != 0;
    })) << d->status().message;
    EXPECT_FALSE(d->status().armed);
    EXPECT_TRUE(emu.process->waitForLine("overcurrent", 1s));
    // Explicit re-arm clears the latched fault and works again.
    EXPECT_TRUE(d->arm().ok());
    EXPECT_EQ(d->status().fault_flags, 0u);
}

TEST(CoilLinkPtyV1, OpenCoilIsDetectedFromMeasuredCurrents) {
    Emulator emu = startEmulator({"--open-coil-at", "0.5"});
    auto d = open(emu.pty, WireProtocol::V1);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->arm().ok());
    // A steady 1 A on coil 1: once settled, 0 A measured is far outside the tolerance.
    ASSERT_TRUE(eventually(*d, 6s, [&](const microsteer::coils::CoilStatus& s) {
        (void)d->apply({1.0, 0, 0, 0, 0, 0});
        return !s.armed;
    }));
    const auto s = d->status();
    EXPECT_NE(s.fault_flags & bit(CoilFault::OpenOrShortedCoil), 0u) << s.message;
    EXPECT_NE(s.message.find("coil 1"), std::string::npos) << s.message;
}

}  // namespace
