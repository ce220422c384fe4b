// SET_WAVEFORM against the real microsteer-amp-emulator over a real pseudo-terminal, in raw
// protocol v1 frames (the driver's own use is WaveformDriverPtyTest.cpp): the emulator renders the
// rotating field itself between the host's frames, and its own watchdog ends it. No assertion
// on the host's timing: the rotation is checked by its geometry, the watchdog on the
// emulator's own clock, as CoilLinkPtyV1 does.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "microsteer/coils/PosixSerialTransport.h"
#include "microsteer/coils/ProtocolV1.h"
#include "support/ChildProcess.h"

namespace {

using namespace std::chrono_literals;
using microsteer::coils::PosixSerialTransport;
using microsteer::testing::ChildProcess;
namespace v1 = microsteer::coils::v1;

struct RawHost {
    std::unique_ptr<PosixSerialTransport> port;
    v1::Decoder decoder;
    std::uint16_t seq{1};

    void sendOnly(v1::MessageType type, const std::vector<std::uint8_t>& payload = {}) {
        ASSERT_TRUE(port->write(v1::encodeFrame(seq++, type, payload), 1s).ok());
    }
    // Sends one frame and returns the reply with its sequence number (generous timeout: a
    // loaded machine).
    std::optional<v1::Frame> exchange(v1::MessageType type,
                                      const std::vector<std::uint8_t>& payload = {}) {
        const std::uint16_t mine = seq;
        sendOnly(type, payload);
        const auto deadline = std::chrono::steady_clock::now() + 3s;
        std::vector<v1::Frame> frames;
        std::uint8_t buffer[256];
        while (std::chrono::steady_clock::now() < deadline) {
            const auto n = port->read(buffer, 20ms);
            if (!n.ok())
                return std::nullopt;
            decoder.feed(std::span<const std::uint8_t>(buffer, n.value()), frames);
            for (const v1::Frame& f : frames) {
                if (f.sequence == mine)
                    return f;
            }
            frames.clear();
        }
        return std::nullopt;
    }
};

TEST(WaveformPty, TheEmulatorRendersTheRotationItselfAndItsWatchdogStopsIt) {
    ChildProcess emu(MICROSTEER_EMULATOR_EXE, {"--protocol", "v1"});
    ASSERT_TRUE(emu.waitForLine("/dev/", 10s));
    const std::string pty = emu.lines().front();
    auto port = PosixSerialTransport::open(pty, 115200);
    ASSERT_TRUE(port.ok()) << port.error().message;
    RawHost host;
    host.port = std::move(port.value());

    const auto hello = host.exchange(v1::MessageType::Hello);
    ASSERT_TRUE(hello && hello->type == v1::MessageType::HelloReply);
    const auto info = v1::decodeHelloInfo(hello->payload);
    ASSERT_TRUE(info);
    EXPECT_GE(info->version_major * 100 + info->version_minor, 101) << "1.1 has SET_WAVEFORM";
    ASSERT_EQ(host.exchange(v1::MessageType::Arm)->type, v1::MessageType::Ack);
    // 1 Hz, 1 A: +x on cos, +y on sin (well within the slew: 6.3 A/s). Slow enough that a host
    // held up for less than half a second still tells the sense of the rotation.
    v1::WaveformInfo w;
    w.frequency_mHz = 1000;
    w.coils[0] = {0, 1000, 0};
    w.coils[2] = {0, 0, 1000};
    const auto ack = host.exchange(v1::MessageType::SetWaveform, *v1::encodeWaveformInfo(w));
    ASSERT_TRUE(ack);
    ASSERT_EQ(ack->type, v1::MessageType::Ack);

    // Only STATUS requests from here (they feed the watchdog too): whatever turns, the
    // emulator turns it.
    std::vector<double> angles;
    const auto until = std::chrono::steady_clock::now() + 2000ms;
    while (std::chrono::steady_clock::now() < until) {
        const auto s = host.exchange(v1::MessageType::StatusRequest);
        ASSERT_TRUE(s && s->type == v1::MessageType::Status);
        const auto status = v1::decodeStatusInfo(s->payload);
        ASSERT_TRUE(status);
        const double x = status->measured_mA[0] / 1000.0;
        const double y = status->measured_mA[2] / 1000.0;
        if (!angles.empty() || std::hypot(x, y) > 0.9) {  // past the first slew from zero
            EXPECT_NEAR(std::hypot(x, y), 1.0, 0.03) << "a circle of 1 A";
            angles.push_back(std::atan2(y, x));
        }
        std::this_thread::sleep_for(15ms);
    }
    ASSERT_GE(angles.size(), 10u);
    // Counter-clockwise, never backwards, and more than a whole turn in 2 s (2 at 1 Hz; a
    // host-side staircase would have stood still between our frames of nothing).
    double turned = 0.0;
    for (std::size_t i = 1; i < angles.size(); ++i) {
        const double step = std::remainder(angles[i] - angles[i - 1], 2.0 * M_PI);
        EXPECT_GT(step, -0.1) << i;
        turned += step;
    }
    EXPECT_GT(turned, 2.0 * M_PI);

    // The host falls silent: the emulator's watchdog zeroes the rotating field as it zeroes a
    // static one, 200 ms after the last valid frame on its own clock.
    const std::size_t before = emu.lineCount();
    const auto line = emu.waitForLine("watchdog zeroed", 5s, before);
    ASSERT_TRUE(line) << "the emulator never zeroed the waveform";
    const auto at = line->find("silent_us=");
    ASSERT_NE(at, std::string::npos);
    const long silent_us = std::stol(line->substr(at + 10));
    EXPECT_GE(silent_us, 200000);
    EXPECT_LE(silent_us, 231000);
    EXPECT_TRUE(emu.waitForLine("every coil at zero", 1s, before));
    const auto s = host.exchange(v1::MessageType::StatusRequest);
    ASSERT_TRUE(s);
    const auto status = v1::decodeStatusInfo(s->payload);
    ASSERT_TRUE(status);
    EXPECT_FALSE(status->armed);
    for (const std::int32_t mA : status->measured_mA)
        EXPECT_LT(std::abs(mA), 20) << "noise only";
}

}  // namespace
