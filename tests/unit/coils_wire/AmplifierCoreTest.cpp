// The portable amplifier logic on a simulated clock: exact, no sleeping.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "microsteer/amplifier/AmplifierCore.h"
#include "microsteer/coils/CoilDriver.h"

namespace {

using namespace microsteer;
using namespace microsteer::amplifier;
namespace v1 = microsteer::coils::v1;
using std::chrono::microseconds;
using std::chrono::milliseconds;

struct Harness {
    AmplifierCore amp{config()};
    std::uint16_t seq{1};
    v1::Decoder decoder;

    static AmplifierConfig config() {
        AmplifierConfig c;
        c.noise_sigma_A = 0.0;
        c.slew_A_per_s = 100.0;
        return c;
    }
    std::vector<v1::Frame> send(v1::MessageType type, std::vector<std::uint8_t> payload,
                                milliseconds at) {
        amp.receive(v1::encodeFrame(seq++, type, payload), at);
        amp.tick(at);
        std::vector<v1::Frame> replies;
        decoder.feed(amp.takeOutput(), replies);
        return replies;
    }
    std::vector<v1::Frame> setCurrents(v1::Milliamps6 mA, milliseconds at) {
        return send(v1::MessageType::SetCurrents, v1::encodeCurrents(mA), at);
    }
};

TEST(AmplifierCore, WatchdogZeroesEveryCoilAfter200msWithoutAValidFrame) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    h.setCurrents({1000, 1000, 1000, 1000, 1000, 1000}, milliseconds(10));
    h.amp.tick(milliseconds(100));
    EXPECT_DOUBLE_EQ(h.amp.output_A()[0], 1.0);
    h.amp.tick(milliseconds(209));  // 199 ms after the last valid frame
    EXPECT_TRUE(h.amp.armed());
    h.amp.tick(milliseconds(210));  // 200 ms
    EXPECT_FALSE(h.amp.armed());
    for (double a : h.amp.output_A())
        EXPECT_EQ(a, 0.0);
    EXPECT_NE(h.amp.faultFlags() & static_cast<std::uint32_t>(coils::CoilFault::WatchdogExpired),
              0u);
    bool logged = false;
    for (const auto& e : h.amp.takeEvents())
        logged |= e.kind == AmplifierEventKind::WatchdogZeroed;
    EXPECT_TRUE(logged);
}

TEST(AmplifierCore, CorruptFramesDoNotFeedTheWatchdog) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    auto bad = v1::encodeFrame(99, v1::MessageType::Heartbeat);
    bad.back() ^= 0xFF;
    for (int t = 50; t < 200; t += 50)
        h.amp.receive(bad, milliseconds(t));
    h.amp.tick(milliseconds(200));
    EXPECT_FALSE(h.amp.armed());
    EXPECT_EQ(h.amp.rxErrors(), 3u);
}

TEST(AmplifierCore, HeartbeatsKeepItArmed) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    for (int t = 20; t <= 1000; t += 20)
        h.send(v1::MessageType::Heartbeat, {}, milliseconds(t));
    EXPECT_TRUE(h.amp.armed());
}

TEST(AmplifierCore, DisarmZeroesAtOnce) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    h.setCurrents({2000, 0, 0, 0, 0, 0}, milliseconds(1));
    h.amp.tick(milliseconds(50));
    ASSERT_DOUBLE_EQ(h.amp.output_A()[0], 2.0);
    const auto r = h.send(v1::MessageType::Disarm, {}, milliseconds(51));
    EXPECT_EQ(h.amp.output_A()[0], 0.0);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].type, v1::MessageType::Ack);
}

TEST(AmplifierCore, OverLimitIsRefusedWholeNotClipped) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    h.setCurrents({1000, 0, 0, 0, 0, 0}, milliseconds(1));
    const auto r = h.setCurrents({6000, 100, 0, 0, 0, 0}, milliseconds(2));  // limit 5 A
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].type, v1::MessageType::Nack);
    EXPECT_EQ(v1::decodeNack(r[0].payload)->reason, v1::NackReason::OverLimit);
    h.amp.tick(milliseconds(100));
    EXPECT_DOUBLE_EQ(h.amp.output_A()[0], 1.0);  // the previous command stands
    EXPECT_DOUBLE_EQ(h.amp.output_A()[1], 0.0);
}

TEST(AmplifierCore, SetCurrentsWhileDisarmedIsNacked) {
    Harness h;
    const auto r = h.setCurrents({1000, 0, 0, 0, 0, 0}, milliseconds(0));
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(v1::decodeNack(r[0].payload)->reason, v1::NackReason::NotArmed);
    EXPECT_EQ(h.amp.output_A()[0], 0.0);
}

TEST(AmplifierCore, OutputsFollowAtTheSlewLimit) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    h.setCurrents({3000, 0, 0, 0, 0, 0}, milliseconds(0));
    h.amp.tick(milliseconds(10));  // 100 A/s * 10 ms = 1 A
    EXPECT_NEAR(h.amp.output_A()[0], 1.0, 1e-9);
    h.amp.tick(milliseconds(40));
    EXPECT_NEAR(h.amp.output_A()[0], 3.0, 1e-9);
}

TEST(AmplifierCore, InjectedOvercurrentZeroesDisarmsAndLatches) {
    Harness h;
    h.amp.injectOvercurrentAt(milliseconds(30), 0);
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    h.setCurrents({1000, 0, 0, 0, 0, 0}, milliseconds(10));
    h.amp.tick(milliseconds(30));
    EXPECT_FALSE(h.amp.armed());
    EXPECT_EQ(h.amp.output_A()[0], 0.0);
    EXPECT_NE(h.amp.faultFlags() & static_cast<std::uint32_t>(coils::CoilFault::Overcurrent), 0u);
    h.send(v1::MessageType::Arm, {}, milliseconds(40));  // explicit re-arm clears the latch
    EXPECT_TRUE(h.amp.armed());
    EXPECT_EQ(h.amp.faultFlags(), 0u);
}

// The emulator renders SET_WAVEFORM itself, every tick (1 ms in microsteer-amp-emulator): a
// 5 Hz rotation, +x on cos and +y on sin at 1 A, crosses zero every 100 ms on each coil, +y a
// quarter turn behind +x; the HELLO says 1.1, the version that has it.
TEST(AmplifierCore, RendersARotatingWaveformAtItsOwnRateAndAFaultEndsIt) {
    Harness h;
    const auto hello = h.send(v1::MessageType::Hello, {}, milliseconds(0));
    ASSERT_EQ(hello.size(), 1u);
    EXPECT_EQ(v1::decodeHelloInfo(hello[0].payload)->version_minor, 1);
    h.send(v1::MessageType::Arm, {}, milliseconds(0));
    v1::WaveformInfo w;
    w.frequency_mHz = 5000;
    w.coils[0] = {0, 1000, 0};
    w.coils[2] = {0, 0, 1000};
    const auto r =
        h.send(v1::MessageType::SetWaveform, *v1::encodeWaveformInfo(w), milliseconds(1));
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].type, v1::MessageType::Ack);
    std::vector<double> x_crossings_ms;
    double previous_x = h.amp.output_A()[0];
    for (int t = 2; t <= 1100; ++t) {
        if (t % 50 == 0)
            h.send(v1::MessageType::Heartbeat, {}, milliseconds(t));
        else
            h.amp.tick(milliseconds(t));
        const double x = h.amp.output_A()[0];
        const double y = h.amp.output_A()[2];
        ASSERT_LE(std::hypot(x, y), 1.0 + 1e-9) << t;
        if (t > 50 && (previous_x > 0.0) != (x > 0.0)) {
            // Linear interpolation between the two updates around the crossing.
            x_crossings_ms.push_back(t - 1 + previous_x / (previous_x - x));
            // cos crosses zero at θ = π/2 (going down) or 3π/2 (going up): sin = ±1 there.
            EXPECT_NEAR(std::abs(y), 1.0, 0.01) << t;
            EXPECT_EQ(y > 0.0, x < previous_x) << t;
        }
        previous_x = x;
    }
    ASSERT_GE(x_crossings_ms.size(), 10u);
    for (std::size_t i = 0; i < x_crossings_ms.size(); ++i) {
        // From phase 0 at 1 ms: cos crosses zero at 1 + 50 + 100 k ms.
        const double expected = 51.0 + 100.0 * static_cast<double>(i);
        EXPECT_NEAR(x_crossings_ms[i], expected, 0.05) << i;
    }
    h.amp.injectOvercurrentAt(milliseconds(1101), 0);
    h.amp.tick(milliseconds(1101));
    h.amp.tick(milliseconds(1150));
    for (const double a : h.amp.output_A())
        EXPECT_EQ(a, 0.0);
}

}  // namespace
