// SET_WAVEFORM on the portable peer the firmware and the emulator run: refusals, the rotating
// field rendered at every tick, phase continuity when f, alpha and amplitude change mid-play,
// and the commands and the watchdog that end it. Simulated clock, the host's own codec.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "microsteer/amplifier/portable/V1Peer.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/ProtocolV1.h"

namespace {

using namespace microsteer;
namespace portable = microsteer::amplifier::portable;
namespace v1 = microsteer::coils::v1;
constexpr double kTwoPi = 6.283185307179586;

struct SilentIo : portable::V1PeerIo {
    std::vector<std::uint8_t> out;
    void write(const std::uint8_t* bytes, std::size_t count) override {
        out.insert(out.end(), bytes, bytes + count);
    }
    void measure(std::int32_t m[portable::kCoils], std::int16_t& t) override {
        for (std::size_t i = 0; i < portable::kCoils; ++i)
            m[i] = 0;
        t = 0;
    }
    void onEvent(portable::PeerEvent, std::int64_t, std::int64_t) override {}
};

// Limits 2000 mA, up to 100 Hz; a slew so fast the outputs are the rendered setpoints.
portable::V1PeerConfig config() {
    portable::V1PeerConfig c{};
    for (std::size_t i = 0; i < portable::kCoils; ++i) {
        c.limit_mA[i] = 2000;
        c.hello_max_current_mA[i] = 2000;
    }
    c.watchdog_us = 200000;
    c.slew_A_per_s = 1e9;
    c.waveform_max_frequency_mHz = 100000;
    return c;
}

struct Harness {
    SilentIo io;
    portable::V1Peer peer{config(), io};
    std::uint16_t seq{1};
    v1::Decoder decoder;

    std::vector<v1::Frame> send(v1::MessageType type, const std::vector<std::uint8_t>& payload,
                                std::int64_t at_us) {
        const auto bytes = v1::encodeFrame(seq++, type, payload);
        peer.receive(bytes.data(), bytes.size(), at_us);
        peer.tick(at_us);
        std::vector<v1::Frame> replies;
        decoder.feed(io.out, replies);
        io.out.clear();
        return replies;
    }
    std::vector<v1::Frame> waveform(const v1::WaveformInfo& w, std::int64_t at_us) {
        return send(v1::MessageType::SetWaveform, *v1::encodeWaveformInfo(w), at_us);
    }
    std::vector<double> setpoints() const {
        std::vector<double> s;
        for (std::size_t i = 0; i < portable::kCoils; ++i)
            s.push_back(peer.setpoint_A(i));
        return s;
    }
};

// A rolling field (γ = ψ = 90°: RotatingField.h's B = A (sin α sin θ, −cos α sin θ, cos θ)) on
// ideal pairs, 1 mA per unit of field in both coils of a pair, toward zero as the host rounds.
v1::WaveformInfo rolling(std::int32_t f_mHz, double alpha_rad, double amplitude_mA) {
    const auto mA = [](double v) { return static_cast<std::int32_t>(std::trunc(v)); };
    const v1::WaveformCoil x{0, 0, mA(amplitude_mA * std::sin(alpha_rad))};
    const v1::WaveformCoil y{0, 0, mA(-amplitude_mA * std::cos(alpha_rad))};
    const v1::WaveformCoil z{0, mA(amplitude_mA), 0};
    return v1::WaveformInfo{f_mHz, {x, x, y, y, z, z}};
}

v1::NackReason nackReason(const std::vector<v1::Frame>& r) {
    EXPECT_EQ(r.size(), 1u);
    EXPECT_EQ(r.at(0).type, v1::MessageType::Nack);
    return v1::decodeNack(r.at(0).payload)->reason;
}

TEST(PortableV1PeerWaveform, RefusesWhileDisarmedAtAWrongLengthBeyondALimitOrTooFast) {
    Harness h;
    const v1::WaveformInfo ok = rolling(5000, 0.0, 1500.0);
    EXPECT_EQ(nackReason(h.waveform(ok, 1000)), v1::NackReason::NotArmed);
    h.send(v1::MessageType::Arm, {}, 2000);
    auto payload = *v1::encodeWaveformInfo(ok);
    payload.pop_back();
    EXPECT_EQ(nackReason(h.send(v1::MessageType::SetWaveform, payload, 3000)),
              v1::NackReason::BadLength);
    // A peak of sqrt(1500² + 1400²) = 2052 mA on -y: refused whole, although each term alone
    // is within the 2000 mA limit.
    v1::WaveformInfo over = ok;
    over.coils[3] = {0, 1500, 1400};
    EXPECT_EQ(nackReason(h.waveform(over, 4000)), v1::NackReason::OverLimit);
    // 500 + sqrt(1200² + 900²) = 2000 mA exactly: accepted.
    v1::WaveformInfo at_limit = ok;
    at_limit.coils[3] = {-500, 1200, 900};
    v1::WaveformInfo too_fast = ok;
    too_fast.frequency_mHz = 100001;
    EXPECT_EQ(nackReason(h.waveform(too_fast, 5000)), v1::NackReason::OverLimit);
    too_fast.frequency_mHz = -100001;
    EXPECT_EQ(nackReason(h.waveform(too_fast, 6000)), v1::NackReason::OverLimit);
    h.peer.tick(7000);
    EXPECT_FALSE(h.peer.waveformPlaying());
    for (const double a : h.setpoints())
        EXPECT_EQ(a, 0.0);

    at_limit.frequency_mHz = -100000;
    const auto r = h.waveform(at_limit, 8000);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].type, v1::MessageType::Ack);
    const std::uint16_t applied = static_cast<std::uint16_t>(h.seq - 1);
    EXPECT_TRUE(h.peer.waveformPlaying());
    EXPECT_DOUBLE_EQ(h.peer.setpoint_A(3), -0.5 + 1.2);  // phase 0: bias + cos
    const auto s = h.send(v1::MessageType::StatusRequest, {}, 9000);
    EXPECT_EQ(v1::decodeStatusInfo(s.at(0).payload)->last_applied_sequence, applied);
    // A refused waveform while one plays leaves it playing.
    EXPECT_EQ(nackReason(h.waveform(over, 10000)), v1::NackReason::OverLimit);
    EXPECT_TRUE(h.peer.waveformPlaying());
    EXPECT_EQ(h.peer.waveform().phaseUnits(), (1000000000 - 100000 * 2000) % 1000000000);
}

// The "changing f, alpha or amplitude never makes the field jump", made precise. Between
// two updates dt apart, with the waveform O in force before and N after (phase θ, then
// θ' = θ + 2π f_N dt), each coil's change splits as
//     |I_N(θ') − I_O(θ)| ≤ |I_N(θ') − I_N(θ)| + |I_N(θ) − I_O(θ)|
//                        ≤ 2π |f_N| dt · R_N  +  |Δbias| + sqrt(Δcos² + Δsin²)
// with R_N = sqrt(cos_N² + sin_N²): one update's natural change plus the change of the
// parameters themselves (zero when only f changes). A phase that restarted, or one computed
// from the time at the new frequency, would jump by up to 2R here: the changes come at
// θ = π, where a restart to 0 moves the z pair by 2 A.
TEST(PortableV1PeerWaveform, ChangingFrequencyAlphaAndAmplitudeMidPlayNeverJumps) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    struct Change {
        std::int64_t at_us;
        v1::WaveformInfo w;
    };
    const double deg = kTwoPi / 360.0;
    // 2 Hz from 1 ms: at 1.251 s 2.5 turns, θ = π. Then 2.4 Hz and alpha 0 -> 30°; at 1.601 s
    // amplitude 1.5 A -> 1.0 A and 1 Hz; at 1.8 s f alone, 1 Hz -> 7 Hz.
    const std::vector<Change> changes{{1000, rolling(2000, 0.0, 1500.0)},
                                      {1251000, rolling(2400, 30 * deg, 1500.0)},
                                      {1601000, rolling(1000, 30 * deg, 1000.0)},
                                      {1800000, rolling(7000, 30 * deg, 1000.0)}};
    ASSERT_EQ(h.waveform(changes[0].w, changes[0].at_us).at(0).type, v1::MessageType::Ack);
    std::size_t in_force = 0;
    std::vector<double> before = h.setpoints();
    double largest_step_A = 0.0;
    for (std::int64_t t = 2000; t <= 2000000; t += 1000) {
        const std::size_t was = in_force;
        if (in_force + 1 < changes.size() && changes[in_force + 1].at_us == t) {
            ++in_force;
            ASSERT_EQ(h.waveform(changes[in_force].w, t).at(0).type, v1::MessageType::Ack);
        } else if (t % 50000 == 0) {
            h.send(v1::MessageType::Heartbeat, {}, t);
        } else {
            h.peer.tick(t);
        }
        const std::vector<double> after = h.setpoints();
        const v1::WaveformInfo& o = changes[was].w;
        const v1::WaveformInfo& n = changes[in_force].w;
        for (std::size_t k = 0; k < portable::kCoils; ++k) {
            const v1::WaveformCoil& a = o.coils[k];
            const v1::WaveformCoil& b = n.coils[k];
            const double natural_mA =
                kTwoPi * std::abs(n.frequency_mHz / 1000.0) * 1e-3 * std::hypot(b.cos_mA, b.sin_mA);
            const double change_mA =
                std::abs(b.bias_mA - a.bias_mA) +
                std::hypot(double(b.cos_mA - a.cos_mA), double(b.sin_mA - a.sin_mA));
            const double step_A = std::abs(after[k] - before[k]);
            ASSERT_LE(step_A, (natural_mA + change_mA) / 1000.0 + 1e-9)
                << "coil " << k << " at t = " << t << " us";
            largest_step_A = std::max(largest_step_A, step_A);
        }
        before = after;
    }
    // It did rotate (the bound is not met by standing still): 7 Hz at 1 A moves up to 44 mA
    // an update.
    EXPECT_GT(largest_step_A, 0.040);
    // And the phase is the exact integral of the frequencies in force, update by update.
    const std::int64_t expected = (2000LL * (1250000 - 1000) + 2400LL * (1600000 - 1250000) +
                                   1000LL * (1799000 - 1600000) + 7000LL * (2000000 - 1799000)) %
                                  1000000000;
    EXPECT_EQ(h.peer.waveform().phaseUnits(), expected);
}

TEST(PortableV1PeerWaveform, SetCurrentsAndDisarmReplaceIt) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    h.waveform(rolling(5000, 0.0, 1500.0), 1000);
    h.peer.tick(51000);
    ASSERT_TRUE(h.peer.waveformPlaying());
    h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({100, 200, 300, 400, 500, 600}), 52000);
    EXPECT_FALSE(h.peer.waveformPlaying());
    for (std::int64_t t = 53000; t < 80000; t += 1000) {
        h.peer.tick(t);
        ASSERT_DOUBLE_EQ(h.peer.output_A(5), 0.6);
    }
    h.waveform(rolling(5000, 0.0, 1500.0), 90000);
    ASSERT_TRUE(h.peer.waveformPlaying());
    EXPECT_EQ(h.peer.waveform().phaseUnits(), 0);  // a new start, not a continuation
    h.peer.tick(100000);
    h.send(v1::MessageType::Disarm, {}, 101000);
    EXPECT_FALSE(h.peer.waveformPlaying());
    h.peer.tick(150000);
    for (std::size_t i = 0; i < portable::kCoils; ++i)
        EXPECT_EQ(h.peer.output_A(i), 0.0);
}

TEST(PortableV1PeerWaveform, TheWatchdogEndsItLikeAnyCommandAndARestartBeginsAtPhaseZero) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    h.waveform(rolling(5000, 0.0, 1500.0), 1000);
    for (std::int64_t t = 2000; t <= 300000; t += 1000) {
        if (t % 50000 == 0)
            h.send(v1::MessageType::Heartbeat, {}, t);
        else
            h.peer.tick(t);
    }
    // The last valid frame was at 300 ms. The field keeps turning until 499.999 ms...
    double lowest = 10.0;
    double highest = -10.0;
    for (std::int64_t t = 301000; t < 500000; t += 1000) {
        h.peer.tick(t);
        lowest = std::min(lowest, h.peer.output_A(4));
        highest = std::max(highest, h.peer.output_A(4));
    }
    h.peer.tick(499999);
    EXPECT_TRUE(h.peer.armed());
    EXPECT_LT(lowest, -1.4);  // about a turn at 5 Hz: z swings over ±1.5 A
    EXPECT_GT(highest, 1.4);
    // ...and at 500 ms every coil is at zero, the waveform gone, the fault latched.
    h.peer.tick(500000);
    EXPECT_FALSE(h.peer.armed());
    EXPECT_FALSE(h.peer.waveformPlaying());
    EXPECT_EQ(h.peer.faultFlags(), static_cast<std::uint32_t>(coils::CoilFault::WatchdogExpired));
    for (std::int64_t t = 501000; t < 600000; t += 1000) {
        h.peer.tick(t);
        for (std::size_t i = 0; i < portable::kCoils; ++i)
            ASSERT_EQ(h.peer.output_A(i), 0.0);
    }
    EXPECT_EQ(nackReason(h.waveform(rolling(5000, 0.0, 1500.0), 600000)), v1::NackReason::NotArmed);
    h.send(v1::MessageType::Arm, {}, 601000);
    h.waveform(rolling(5000, 0.0, 1500.0), 602000);
    EXPECT_EQ(h.peer.waveform().phaseUnits(), 0);
    EXPECT_DOUBLE_EQ(h.peer.setpoint_A(4), 1.5);
}

}  // namespace
