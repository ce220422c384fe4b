// The protocol v1 peer the firmware runs (amplifier/portable), driven directly on a simulated
// clock, its replies read back with the host's own decoder.
#include <gtest/gtest.h>

#include <vector>

#include "microsteer/amplifier/portable/V1Peer.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/ProtocolV1.h"

namespace {

using namespace microsteer;
namespace portable = microsteer::amplifier::portable;
namespace v1 = microsteer::coils::v1;

struct Event {
    portable::PeerEvent kind;
    std::int64_t at_us;
    std::int64_t value;
};

struct FakeIo : portable::V1PeerIo {
    std::vector<std::uint8_t> out;
    std::vector<Event> events;
    std::int32_t measured[6] = {11, -22, 33, -44, 55, -66};
    void write(const std::uint8_t* bytes, std::size_t count) override {
        out.insert(out.end(), bytes, bytes + count);
    }
    void measure(std::int32_t m[portable::kCoils], std::int16_t& t) override {
        for (std::size_t i = 0; i < portable::kCoils; ++i)
            m[i] = measured[i];
        t = 2512;
    }
    void onEvent(portable::PeerEvent kind, std::int64_t at, std::int64_t value) override {
        events.push_back({kind, at, value});
    }
};

portable::V1PeerConfig config() {
    portable::V1PeerConfig c{};
    const char name[] = "test-peer";
    std::copy(std::begin(name), std::end(name), c.firmware_name);
    c.version_major = 2;
    c.version_minor = 3;
    c.version_patch = 4;
    for (std::size_t i = 0; i < portable::kCoils; ++i) {
        c.limit_mA[i] = 2000;
        c.hello_max_current_mA[i] = 2000;
    }
    c.watchdog_us = 200000;
    c.slew_A_per_s = 100.0;
    return c;
}

struct Harness {
    FakeIo io;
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
};

bool has(const std::vector<Event>& events, portable::PeerEvent kind) {
    for (const Event& e : events) {
        if (e.kind == kind)
            return true;
    }
    return false;
}

TEST(PortableV1Peer, HelloReportsNameVersionLimitsAndWatchdog) {
    Harness h;
    const auto r = h.send(v1::MessageType::Hello, {}, 0);
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].type, v1::MessageType::HelloReply);
    const auto info = v1::decodeHelloInfo(r[0].payload);
    ASSERT_TRUE(info.has_value());
    EXPECT_EQ(info->firmware_name, "test-peer");
    EXPECT_EQ(info->version_major, 2);
    EXPECT_EQ(info->version_minor, 3);
    EXPECT_EQ(info->version_patch, 4);
    EXPECT_EQ(info->coil_count, 6);
    for (const std::int32_t mA : info->max_current_mA)
        EXPECT_EQ(mA, 2000);
    EXPECT_EQ(info->watchdog_ms, 200);
    EXPECT_TRUE(has(h.io.events, portable::PeerEvent::Connected));
}

TEST(PortableV1Peer, WatchdogExpiryZeroesEveryCoilDisarmsAndLatches) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    const auto r = h.send(v1::MessageType::SetCurrents,
                          v1::encodeCurrents({1500, -1500, 700, -700, 300, -300}), 10000);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].type, v1::MessageType::Ack);
    h.peer.tick(100000);  // 90 ms at 100 A/s: every coil at its setpoint
    EXPECT_DOUBLE_EQ(h.peer.output_A(0), 1.5);
    EXPECT_DOUBLE_EQ(h.peer.output_A(5), -0.3);
    h.peer.tick(209999);  // 199.999 ms after the last valid frame
    EXPECT_TRUE(h.peer.armed());
    EXPECT_DOUBLE_EQ(h.peer.output_A(0), 1.5);
    h.peer.tick(210000);  // 200 ms
    EXPECT_FALSE(h.peer.armed());
    for (std::size_t i = 0; i < portable::kCoils; ++i)
        EXPECT_EQ(h.peer.output_A(i), 0.0) << "coil " << i;
    EXPECT_EQ(h.peer.faultFlags(), static_cast<std::uint32_t>(coils::CoilFault::WatchdogExpired));
    bool logged = false;
    for (const Event& e : h.io.events) {
        if (e.kind == portable::PeerEvent::WatchdogZeroed) {
            logged = true;
            EXPECT_EQ(e.at_us, 210000);
            EXPECT_EQ(e.value, 200000);  // silent for exactly the watchdog
        }
    }
    EXPECT_TRUE(logged);
    EXPECT_TRUE(has(h.io.events, portable::PeerEvent::Zeroed));
    // The outputs stay at zero: a later SET_CURRENTS is refused until the host arms again.
    const auto late =
        h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({100, 0, 0, 0, 0, 0}), 300000);
    ASSERT_EQ(late.size(), 1u);
    ASSERT_EQ(late[0].type, v1::MessageType::Nack);
    EXPECT_EQ(v1::decodeNack(late[0].payload)->reason, v1::NackReason::NotArmed);
    h.peer.tick(400000);
    EXPECT_EQ(h.peer.output_A(0), 0.0);
}

TEST(PortableV1Peer, HeartbeatsKeepItArmedAndCorruptFramesDoNot) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    for (std::int64_t t = 100000; t <= 1000000; t += 100000)
        h.send(v1::MessageType::Heartbeat, {}, t);
    EXPECT_TRUE(h.peer.armed());
    auto corrupt = v1::encodeFrame(h.seq++, v1::MessageType::Heartbeat);
    corrupt.back() ^= 0xFF;
    h.peer.receive(corrupt.data(), corrupt.size(), 1150000);
    h.peer.tick(1200000);
    EXPECT_FALSE(h.peer.armed());
    EXPECT_EQ(h.peer.parserStats().crc_errors, 1u);
}

TEST(PortableV1Peer, OverLimitIsRefusedWholeAndTheSetpointsStay) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({500, 500, 0, 0, 0, 0}), 1000);
    const auto r =
        h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({1000, 1000, 2001, 0, 0, 0}), 2000);
    ASSERT_EQ(r.size(), 1u);
    ASSERT_EQ(r[0].type, v1::MessageType::Nack);
    EXPECT_EQ(v1::decodeNack(r[0].payload)->reason, v1::NackReason::OverLimit);
    h.peer.tick(100000);
    EXPECT_DOUBLE_EQ(h.peer.output_A(0), 0.5);
    EXPECT_EQ(h.peer.output_A(2), 0.0);
    // The most negative int32 is beyond any limit too (no overflow in |value|).
    const auto m = h.send(v1::MessageType::SetCurrents,
                          v1::encodeCurrents({INT32_MIN, 0, 0, 0, 0, 0}), 110000);
    EXPECT_EQ(v1::decodeNack(m[0].payload)->reason, v1::NackReason::OverLimit);
}

TEST(PortableV1Peer, StatusCarriesTheMeasurementFaultsAndLastAppliedSequence) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({1, 2, 3, 4, 5, 6}), 1000);
    const std::uint16_t applied = static_cast<std::uint16_t>(h.seq - 1);
    const auto r = h.send(v1::MessageType::StatusRequest, {}, 2000);
    ASSERT_EQ(r.size(), 1u);
    const auto s = v1::decodeStatusInfo(r[0].payload);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->measured_mA, (v1::Milliamps6{11, -22, 33, -44, 55, -66}));
    EXPECT_EQ(s->temperature_cC, 2512);
    EXPECT_EQ(s->fault_flags, 0u);
    EXPECT_EQ(s->last_applied_sequence, applied);
    EXPECT_TRUE(s->armed);
}

TEST(PortableV1Peer, DisarmZeroesAtOnceAndAPayloadOnAnEmptyMessageIsABadLength) {
    Harness h;
    h.send(v1::MessageType::Arm, {}, 0);
    h.send(v1::MessageType::SetCurrents, v1::encodeCurrents({1000, 0, 0, 0, 0, 0}), 1000);
    h.peer.tick(50000);
    ASSERT_GT(h.peer.output_A(0), 0.0);
    h.send(v1::MessageType::Disarm, {}, 50000);
    EXPECT_EQ(h.peer.output_A(0), 0.0);
    EXPECT_FALSE(h.peer.armed());
    const auto r = h.send(v1::MessageType::Arm, {1}, 60000);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(v1::decodeNack(r[0].payload)->reason, v1::NackReason::BadLength);
    EXPECT_FALSE(h.peer.armed());
    const auto u = h.send(static_cast<v1::MessageType>(0x42), {}, 70000);
    EXPECT_EQ(v1::decodeNack(u[0].payload)->reason, v1::NackReason::UnknownType);
}

}  // namespace
