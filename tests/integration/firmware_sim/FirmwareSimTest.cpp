// The firmware as built for the lab's board (build/firmware/microsteer_mega.elf) on a simulated
// ATmega2560 (simavr): protocol v1 over its real UART code, the duty on the lab's PWM compare
// registers, the 200 ms watchdog and the hardware watchdog, all in simulated CPU time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "SimulatedMega.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/ProtocolV1.h"

namespace {

using namespace microsteer;
using microsteer::testing::SimulatedMega;
namespace v1 = microsteer::coils::v1;
using std::chrono::microseconds;
using std::chrono::milliseconds;

// ATmega2560 data-space addresses (avr-libc's iom2560.h).
constexpr std::uint16_t kPORTA = 0x22;  // ENR/ENL of lab coils 3, 2, 1, 6 (D22..D29)
constexpr std::uint16_t kPORTC = 0x28;  // ENR/ENL of lab coils 4, 5 (D30..D33 on PC7..PC4)
constexpr std::uint16_t kWDTCSR = 0x60;

// Each lab coil's PWMR and PWML compare registers (MegaBoard.h's table).
struct Legs {
    std::uint16_t r;
    std::uint16_t l;
};
constexpr Legs kLabCoil[7] = {{0, 0},         {0x9A, 0x9C},  // 1 +Y: OC3B D2, OC3C D3
                              {0x12C, 0x12A},                // 2 +X: OC5C D44, OC5B D45
                              {0xA8, 0xAA},                  // 3 -Y: OC4A D6, OC4B D7
                              {0xB3, 0xB4},                  // 4 -X: OC2A D10, OC2B D9
                              {0x8A, 0x88},                  // 5 +Z: OC1B D12, OC1A D11
                              {0xAC, 0x128}};                // 6 -Z: OC4C D8, OC5A D46

struct Board {
    std::unique_ptr<SimulatedMega> mega;
    v1::Decoder decoder;
    std::uint16_t seq{1};

    Board() {
        std::string error;
        mega = SimulatedMega::load(MICROSTEER_FIRMWARE_ELF, error);
        if (mega)
            mega->runFor(milliseconds(2));  // boot
        else
            ADD_FAILURE() << error;
    }

    // Sends one frame, runs `run_for`, returns the frames the firmware answered. 6 ms: simavr
    // paces the UART at 250000 baud (it leaves out the double-speed bit), so a 55-byte HELLO
    // reply takes 2.2 ms after the request's 0.4 ms.
    std::vector<v1::Frame> exchange(v1::MessageType type, const std::vector<std::uint8_t>& payload,
                                    microseconds run_for = milliseconds(6)) {
        mega->send(v1::encodeFrame(seq++, type, payload));
        mega->runFor(run_for);
        std::vector<v1::Frame> replies;
        decoder.feed(mega->takeReceived(), replies);
        return replies;
    }

    std::uint8_t r(int lab_coil) const { return mega->data(kLabCoil[lab_coil].r); }
    std::uint8_t l(int lab_coil) const { return mega->data(kLabCoil[lab_coil].l); }
    bool bridgesEnabled() const {
        return mega->data(kPORTA) == 0xFF && (mega->data(kPORTC) & 0xF0) == 0xF0;
    }
    bool bridgesInhibited() const {
        return mega->data(kPORTA) == 0x00 && (mega->data(kPORTC) & 0xF0) == 0x00;
    }
    bool everyLegAtZero() const {
        for (int c = 1; c <= 6; ++c) {
            if (r(c) != 0 || l(c) != 0)
                return false;
        }
        return true;
    }

    // ARM, then the currents, then heartbeats for `hold` so the outputs finish their slew.
    void armAndDrive(const v1::Milliamps6& mA, milliseconds hold) {
        ASSERT_EQ(exchange(v1::MessageType::Arm, {}).at(0).type, v1::MessageType::Ack);
        const auto r = exchange(v1::MessageType::SetCurrents, v1::encodeCurrents(mA));
        ASSERT_EQ(r.at(0).type, v1::MessageType::Ack);
        for (auto t = milliseconds(0); t < hold; t += milliseconds(50))
            exchange(v1::MessageType::Heartbeat, {}, milliseconds(50));
        exchange(v1::MessageType::Heartbeat, {});  // the last valid frame: 6 ms ago on return
    }

    std::optional<v1::StatusInfo> status() {
        const auto r = exchange(v1::MessageType::StatusRequest, {});
        if (r.empty() || r[0].type != v1::MessageType::Status)
            return std::nullopt;
        return v1::decodeStatusInfo(r[0].payload);
    }
};

TEST(FirmwareOnSimulatedMega, AnswersHelloWithItsNameLimitsAndWatchdog) {
    Board b;
    ASSERT_TRUE(b.mega);
    const auto r = b.exchange(v1::MessageType::Hello, {});
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].type, v1::MessageType::HelloReply);
    const auto hello = v1::decodeHelloInfo(r[0].payload);
    ASSERT_TRUE(hello.has_value());
    EXPECT_EQ(hello->firmware_name, "microsteer-mega");
    EXPECT_EQ(hello->coil_count, 6);
    for (const std::int32_t mA : hello->max_current_mA)
        EXPECT_EQ(mA, 5000);  // BoardConfig.h's full scale
    EXPECT_EQ(hello->watchdog_ms, 200);
    // Disarmed after boot: nothing driven, every bridge inhibited.
    EXPECT_TRUE(b.everyLegAtZero());
    EXPECT_TRUE(b.bridgesInhibited());
    const auto refused =
        b.exchange(v1::MessageType::SetCurrents, v1::encodeCurrents({1000, 0, 0, 0, 0, 0}));
    ASSERT_EQ(refused.at(0).type, v1::MessageType::Nack);
    EXPECT_EQ(v1::decodeNack(refused[0].payload)->reason, v1::NackReason::NotArmed);
}

TEST(FirmwareOnSimulatedMega, CurrentsReachTheLabsPwmLegsWithTheLabsSigns) {
    Board b;
    ASSERT_TRUE(b.mega);
    // +x 1 A, -x 1 A, +y -2.5 A, -y 0, +z 0.5 A, -z 5 A; full scale 5 A on every coil.
    b.armAndDrive({1000, 1000, -2500, 0, 500, 5000}, milliseconds(100));
    EXPECT_TRUE(b.bridgesEnabled());
    // +x is lab coil 2, positive duty 0.2: PWMR 51.
    EXPECT_EQ(b.r(2), 51);
    EXPECT_EQ(b.l(2), 0);
    // -x is lab coil 4, whose duty the lab negates (set4(-Bx)): PWML 51.
    EXPECT_EQ(b.r(4), 0);
    EXPECT_EQ(b.l(4), 51);
    // +y -2.5 A is lab coil 1 at duty -0.5: PWML 127 (127.5 truncated).
    EXPECT_EQ(b.r(1), 0);
    EXPECT_EQ(b.l(1), 127);
    // -y at zero: lab coil 3 off.
    EXPECT_EQ(b.r(3), 0);
    EXPECT_EQ(b.l(3), 0);
    // +z 0.5 A: lab coil 5 PWMR 25 (25.5 truncated).
    EXPECT_EQ(b.r(5), 25);
    EXPECT_EQ(b.l(5), 0);
    // -z 5 A: lab coil 6 at duty -1, PWML full on.
    EXPECT_EQ(b.r(6), 0);
    EXPECT_EQ(b.l(6), 255);
    const auto s = b.status();
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->armed);
    EXPECT_EQ(s->fault_flags, 0u);
}

TEST(FirmwareOnSimulatedMega, WatchdogZeroesEveryLegAndInhibitsTheBridgesWhenTheHostFallsSilent) {
    Board b;
    ASSERT_TRUE(b.mega);
    b.armAndDrive({2000, 2000, 2000, 2000, 2000, 2000}, milliseconds(100));
    ASSERT_TRUE(b.bridgesEnabled());
    ASSERT_FALSE(b.everyLegAtZero());
    // The host dies. 186 ms after its last frame the duty is still on (the watchdog is 200 ms)...
    b.mega->runFor(milliseconds(180));
    EXPECT_TRUE(b.bridgesEnabled());
    EXPECT_FALSE(b.everyLegAtZero());
    // ...and 216 ms after it every leg is at zero.
    b.mega->runFor(milliseconds(30));
    EXPECT_TRUE(b.everyLegAtZero());
    EXPECT_TRUE(b.bridgesInhibited());
    const auto s = b.status();
    ASSERT_TRUE(s.has_value());
    EXPECT_FALSE(s->armed);
    EXPECT_EQ(s->fault_flags, static_cast<std::uint32_t>(coils::CoilFault::WatchdogExpired));
    // Only an explicit ARM brings the coils back.
    b.mega->runFor(milliseconds(100));
    EXPECT_TRUE(b.everyLegAtZero());
}

// A host asking for more than the link carries (every STATUS reply is 42 bytes for a 9-byte
// request) must not keep the main loop in its receive path: before, the loop took every byte
// that had arrived, the replies filled the transmit buffer, and one pass lasted as long as the
// flood, longer than the hardware watchdog: the board reset and dropped the field.
TEST(FirmwareOnSimulatedMega, AFloodOfRequestsNeitherResetsTheBoardNorStarvesTheWatchdog) {
    Board b;
    ASSERT_TRUE(b.mega);
    b.armAndDrive({2000, 0, 0, 0, 0, 0}, milliseconds(100));
    ASSERT_EQ(b.r(2), 102);
    for (int i = 0; i < 300; ++i) {
        b.mega->send(v1::encodeFrame(b.seq++, v1::MessageType::StatusRequest, {}));
        b.mega->send(v1::encodeFrame(b.seq++, v1::MessageType::Heartbeat, {}));
    }
    // 300 x 18 bytes in, 300 x 54 bytes of replies: the link carries about a third of them, the
    // rest is dropped in the receive buffer. 250 ms into it the host is still talking (or just
    // done), so the board must be armed with its field on.
    b.mega->runFor(milliseconds(250));
    std::vector<v1::Frame> replies;
    b.decoder.feed(b.mega->takeReceived(), replies);
    EXPECT_GT(replies.size(), 60u);
    EXPECT_EQ(b.r(2), 102) << "the field must stay on while the host talks";
    EXPECT_TRUE(b.bridgesEnabled());
    // The last STATUS it sent: still armed, nothing latched (a reset would have disarmed it).
    std::optional<v1::StatusInfo> last;
    for (const v1::Frame& f : replies) {
        if (f.type == v1::MessageType::Status)
            last = v1::decodeStatusInfo(f.payload);
    }
    ASSERT_TRUE(last.has_value());
    EXPECT_TRUE(last->armed);
    EXPECT_EQ(last->fault_flags, 0u);
}

TEST(FirmwareOnSimulatedMega, HardwareWatchdogResetsAHungMcuAndTheBoardComesBackDisarmed) {
    Board b;
    ASSERT_TRUE(b.mega);
    EXPECT_NE(b.mega->data(kWDTCSR) & 0x08, 0) << "WDE: the hardware watchdog is on";
    b.armAndDrive({2000, 0, 0, 0, 0, 0}, milliseconds(100));
    ASSERT_EQ(b.r(2), 102);
    b.mega->hang();
    b.mega->runFor(milliseconds(100));  // hung: nothing runs, the duty stays
    EXPECT_EQ(b.r(2), 102);
    // WDTO_120MS (nominal; simavr times it from the 128 kHz oscillator): reset, and the
    // firmware restarts with everything off.
    bool reset = false;
    for (int ms = 0; ms < 200 && !reset; ++ms) {
        b.mega->runFor(milliseconds(1));
        reset = b.mega->data(kPORTA) == 0x00;
    }
    ASSERT_TRUE(reset) << "no reset within 300 ms of the hang";
    b.mega->unhang();
    b.mega->runFor(milliseconds(5));
    EXPECT_TRUE(b.everyLegAtZero());
    EXPECT_TRUE(b.bridgesInhibited());
    const auto hello = b.exchange(v1::MessageType::Hello, {});
    ASSERT_EQ(hello.size(), 1u);
    EXPECT_EQ(hello[0].type, v1::MessageType::HelloReply);
    const auto s = b.status();
    ASSERT_TRUE(s.has_value());
    EXPECT_FALSE(s->armed);
}

// +x (lab coil 2) and +y (lab coil 1) as the board drives them: PWMR − PWML, in 1/255 of full
// scale (both channels' duty sign is +).
int signedDuty(const Board& b, int lab_coil) {
    return static_cast<int>(b.r(lab_coil)) - static_cast<int>(b.l(lab_coil));
}

// Where a sampled signed duty changes sign, the midpoint between the last sample of one sign
// and the first of the other (the PWM reads 0 for |duty| < 1/255 around the crossing).
std::vector<double> signChanges_ms(const std::vector<int>& duty, double step_ms) {
    std::vector<double> out;
    int last_sign = 0;
    std::size_t last_index = 0;
    for (std::size_t i = 0; i < duty.size(); ++i) {
        const int sign = (duty[i] > 0) - (duty[i] < 0);
        if (sign == 0)
            continue;
        if (last_sign != 0 && sign != last_sign)
            out.push_back(0.5 * static_cast<double>(last_index + i) * step_ms);
        last_sign = sign;
        last_index = i;
    }
    return out;
}

v1::WaveformInfo fiveHertzOnXAndY() {
    v1::WaveformInfo w;
    w.frequency_mHz = 5000;
    w.coils[0] = {0, 2000, 0};  // +x: 2 A cos
    w.coils[2] = {0, 0, 2000};  // +y: 2 A sin
    return w;
}

TEST(FirmwareOnSimulatedMega, RendersARotatingWaveformOnTheLabsLegsAndItsWatchdogStopsIt) {
    Board b;
    ASSERT_TRUE(b.mega);
    const auto hello = b.exchange(v1::MessageType::Hello, {});
    ASSERT_EQ(hello.size(), 1u);
    EXPECT_EQ(v1::decodeHelloInfo(hello[0].payload)->version_minor, 1);
    ASSERT_EQ(b.exchange(v1::MessageType::Arm, {}).at(0).type, v1::MessageType::Ack);
    // Beyond the 5 A full scale on +y (3 + 4 > 5 at the peak, though each term is within it).
    v1::WaveformInfo over = fiveHertzOnXAndY();
    over.coils[2] = {3000, 0, 2001};
    const auto refused = b.exchange(v1::MessageType::SetWaveform, *v1::encodeWaveformInfo(over));
    ASSERT_EQ(refused.at(0).type, v1::MessageType::Nack);
    EXPECT_EQ(v1::decodeNack(refused[0].payload)->reason, v1::NackReason::OverLimit);
    b.mega->send(v1::encodeFrame(b.seq++, v1::MessageType::SetWaveform,
                                 *v1::encodeWaveformInfo(fiveHertzOnXAndY())));
    // 1 ms samples of both coils for 1 s, a heartbeat every 50 ms.
    std::vector<int> x;
    std::vector<int> y;
    for (int ms = 0; ms < 1000; ++ms) {
        if (ms % 50 == 49)
            b.mega->send(v1::encodeFrame(b.seq++, v1::MessageType::Heartbeat, {}));
        b.mega->runFor(milliseconds(1));
        x.push_back(signedDuty(b, 2));
        y.push_back(signedDuty(b, 1));
    }
    std::vector<v1::Frame> replies;
    b.decoder.feed(b.mega->takeReceived(), replies);
    ASSERT_FALSE(replies.empty());
    EXPECT_EQ(replies.front().type, v1::MessageType::Ack) << "the SET_WAVEFORM";
    EXPECT_TRUE(b.bridgesEnabled());
    // 5 Hz: each coil changes sign every 100 ms (the board's own clock, simulated cycles).
    const auto x_changes = signChanges_ms(x, 1.0);
    const auto y_changes = signChanges_ms(y, 1.0);
    ASSERT_GE(x_changes.size(), 9u);
    ASSERT_GE(y_changes.size(), 9u);
    for (std::size_t i = 1; i < x_changes.size(); ++i)
        EXPECT_NEAR(x_changes[i] - x_changes[i - 1], 100.0, 1.5) << i;
    for (std::size_t i = 1; i < y_changes.size(); ++i)
        EXPECT_NEAR(y_changes[i] - y_changes[i - 1], 100.0, 1.5) << i;
    // +y a quarter turn (50 ms) after +x: sin after cos, the field turns from +x to +y.
    EXPECT_NEAR(std::fmod(y_changes[0] - x_changes[0] + 100.0, 100.0), 50.0, 2.0);
    // The peak: 2 A of 5 A is 102 of 255 (truncated), never more.
    int x_peak = 0;
    for (const int d : x)
        x_peak = std::max(x_peak, std::abs(d));
    EXPECT_GE(x_peak, 100);
    EXPECT_LE(x_peak, 102);

    // The host falls silent. 186 ms after its last frame the field still turns...
    b.exchange(v1::MessageType::Heartbeat, {});  // the last valid frame: 6 ms ago on return
    std::vector<int> late;
    for (int ms = 0; ms < 180; ++ms) {
        b.mega->runFor(milliseconds(1));
        late.push_back(signedDuty(b, 2));
        ASSERT_NE(std::abs(signedDuty(b, 2)) + std::abs(signedDuty(b, 1)), 0) << ms;
    }
    EXPECT_GE(signChanges_ms(late, 1.0).size(), 1u);
    EXPECT_TRUE(b.bridgesEnabled());
    // ...and by 216 ms every leg is at zero, every bridge inhibited, and it stays so.
    b.mega->runFor(milliseconds(30));
    EXPECT_TRUE(b.everyLegAtZero());
    EXPECT_TRUE(b.bridgesInhibited());
    const auto s = b.status();
    ASSERT_TRUE(s.has_value());
    EXPECT_FALSE(s->armed);
    EXPECT_EQ(s->fault_flags, static_cast<std::uint32_t>(coils::CoilFault::WatchdogExpired));
    for (int ms = 0; ms < 100; ++ms) {
        b.mega->runFor(milliseconds(1));
        ASSERT_TRUE(b.everyLegAtZero()) << ms;
    }
}

// The firmware renders the waveform once a pass of its main loop: that pass is its update
// rate. A 5 A, 50 Hz waveform asks more than the 100 A/s slew, so the +x leg moves on every
// pass; the mean time between its changes is the pass (simulated time, so exact and
// independent of this machine).
TEST(FirmwareOnSimulatedMega, UpdatesTheWaveformOncePerPassOfItsMainLoop) {
    Board b;
    ASSERT_TRUE(b.mega);
    ASSERT_EQ(b.exchange(v1::MessageType::Arm, {}).at(0).type, v1::MessageType::Ack);
    v1::WaveformInfo w;
    w.frequency_mHz = 50000;
    w.coils[0] = {0, 5000, 0};
    ASSERT_EQ(b.exchange(v1::MessageType::SetWaveform, *v1::encodeWaveformInfo(w)).at(0).type,
              v1::MessageType::Ack);
    int changes = 0;
    int previous = signedDuty(b, 2);
    const auto start = b.mega->now();
    for (int step = 0; step < 4000; ++step) {  // 40 ms in 10 µs steps
        b.mega->runFor(microseconds(10));
        const int d = signedDuty(b, 2);
        changes += d != previous;
        previous = d;
    }
    const double pass_ms = static_cast<double>((b.mega->now() - start).count()) / 1000.0 / changes;
    std::printf("firmware main loop with a waveform: %.3f ms a pass (%d updates in 40 ms)\n",
                pass_ms, changes);
    EXPECT_GT(pass_ms, 0.2);
    EXPECT_LT(pass_ms, 2.0) << "ten updates a turn at 50 Hz need at most 2 ms a pass";
}

}  // namespace
