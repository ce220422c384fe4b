#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "microsteer/coils/ProtocolV1.h"

namespace {

using namespace microsteer::coils::v1;
using Bytes = std::vector<std::uint8_t>;

// Worked out by hand (struct.pack + binascii.crc_hqx in Python), not with the encoder:
// SET_CURRENTS, seq 7, currents {1000, -500, 250, 0, 0, -1} mA; CRC 0x7E42 sent as 42 7E.
const Bytes kGoldenSetCurrents{0xA5, 0x5A, 0x01, 0x07, 0x00, 0x02, 0x18, 0xE8, 0x03, 0x00, 0x00,
                               0x0C, 0xFE, 0xFF, 0xFF, 0xFA, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                               0x00, 0x00, 0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFF, 0xFF, 0x42, 0x7E};
// HEARTBEAT, seq 0x1234, empty payload, CRC 0x8FB3.
const Bytes kGoldenHeartbeat{0xA5, 0x5A, 0x01, 0x34, 0x12, 0x05, 0x00, 0xB3, 0x8F};

// SET_WAVEFORM, seq 9, 2.5 Hz; per coil bias, cos, sin in mA: +x {0, 1000, 0}, -x {0, 1000,
// 0}, +y {0, 0, -1000}, -y {0, 0, -1000}, +z {500, 0, 0}, -z {-1, 8388607, -8388607} (the
// int24 extremes); worked out with struct.pack('<i', v)[:3] and binascii.crc_hqx(b, 0xFFFF):
// length 0x3A = 58, CRC 0x5C2B sent as 2B 5C.
const Bytes kGoldenSetWaveform{
    0xA5, 0x5A, 0x01, 0x09, 0x00, 0x07, 0x3A, 0xC4, 0x09, 0x00, 0x00, 0x00, 0x00, 0x00,
    0xE8, 0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE8, 0x03, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x18, 0xFC, 0xFF, 0x00, 0x00, 0x00, 0x00,
    0x00, 0x00, 0x18, 0xFC, 0xFF, 0xF4, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
    0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0x01, 0x00, 0x80, 0x2B, 0x5C};

WaveformInfo goldenWaveform() {
    WaveformInfo w;
    w.frequency_mHz = 2500;
    w.coils = {WaveformCoil{0, 1000, 0},  WaveformCoil{0, 1000, 0},
               WaveformCoil{0, 0, -1000}, WaveformCoil{0, 0, -1000},
               WaveformCoil{500, 0, 0},   WaveformCoil{-1, 8388607, -8388607}};
    return w;
}

TEST(ProtocolV1, EncodesSetCurrentsToTheGoldenBytes) {
    const Bytes payload = encodeCurrents({1000, -500, 250, 0, 0, -1});
    EXPECT_EQ(encodeFrame(7, MessageType::SetCurrents, payload), kGoldenSetCurrents);
}

TEST(ProtocolV1, EncodesHeartbeatToTheGoldenBytes) {
    EXPECT_EQ(encodeFrame(0x1234, MessageType::Heartbeat), kGoldenHeartbeat);
}

TEST(ProtocolV1, DecodesTheGoldenFrame) {
    Decoder d;
    std::vector<Frame> frames;
    d.feed(kGoldenSetCurrents, frames);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].sequence, 7);
    EXPECT_EQ(frames[0].type, MessageType::SetCurrents);
    const auto mA = decodeCurrents(frames[0].payload);
    ASSERT_TRUE(mA.has_value());
    EXPECT_EQ(*mA, (Milliamps6{1000, -500, 250, 0, 0, -1}));
    EXPECT_EQ(d.stats().errors(), 0u);
}

TEST(ProtocolV1, CommandsGoTowardZeroMeasurementsToNearestNaNIsZero) {
    EXPECT_EQ(toMilliampsTowardZero(1.2345), 1234);  // never above the current asked for
    EXPECT_EQ(toMilliampsTowardZero(1.2349999), 1234);
    EXPECT_EQ(toMilliampsTowardZero(-1.2349999), -1234);
    EXPECT_EQ(toMilliampsTowardZero(-0.0004), 0);
    EXPECT_EQ(toMilliampsTowardZero(-0.001), -1);  // a whole mA in doubles stays that mA
    for (int k = -5000; k <= 5000; ++k)
        ASSERT_EQ(toMilliampsTowardZero(k / 1000.0), k) << k;
    EXPECT_EQ(toMilliampsTowardZero(std::nan("")), 0);
    EXPECT_EQ(toMilliampsTowardZero(1e12), 2147483647);  // saturates, never wraps
    EXPECT_EQ(toMilliampsTowardZero(-1e12), -2147483647);
    EXPECT_EQ(toNearestMilliamps(1.2345), 1235);
    EXPECT_EQ(toNearestMilliamps(std::nan("")), 0);
    EXPECT_EQ(toNearestMilliamps(1e12), 2147483647);
}

TEST(ProtocolV1, TypedPayloadsRoundTrip) {
    HelloInfo h{"microsteer-amp", 1, 2, 3, 6, {5000, 5000, 5000, 5000, 4000, 4000}, 200};
    const auto h2 = decodeHelloInfo(encodeHelloInfo(h));
    ASSERT_TRUE(h2);
    EXPECT_EQ(h2->firmware_name, "microsteer-amp");
    EXPECT_EQ(h2->max_current_mA, h.max_current_mA);
    EXPECT_EQ(h2->watchdog_ms, 200);
    StatusInfo s{{1, -2, 3, -4, 5, -6}, -1234, 0x9, 0xBEEF, true};
    const auto s2 = decodeStatusInfo(encodeStatusInfo(s));
    ASSERT_TRUE(s2);
    EXPECT_EQ(s2->measured_mA, s.measured_mA);
    EXPECT_EQ(s2->temperature_cC, -1234);
    EXPECT_EQ(s2->fault_flags, 0x9u);
    EXPECT_EQ(s2->last_applied_sequence, 0xBEEF);
    EXPECT_TRUE(s2->armed);
    const auto n = decodeNack(encodeNack({5, MessageType::Arm, NackReason::Faulted}));
    ASSERT_TRUE(n);
    EXPECT_EQ(n->reason, NackReason::Faulted);
    EXPECT_FALSE(decodeStatusInfo(Bytes(32, 0)));  // wrong length is refused
}

TEST(ProtocolV1, RefusesAnOversizedPayloadAtEncode) {
    Bytes out;
    EXPECT_FALSE(appendFrame(out, 1, MessageType::Status, Bytes(kMaxPayload + 1, 0)));
    EXPECT_TRUE(out.empty());
}

TEST(ProtocolV1, ByteByByteFeedingFindsTheFrame) {
    Decoder d;
    std::vector<Frame> frames;
    for (const std::uint8_t b : kGoldenSetCurrents)
        d.feed(std::span(&b, 1), frames);
    EXPECT_EQ(frames.size(), 1u);
}

TEST(ProtocolV1, CorruptByteIsCountedAndTheNextFrameIsFound) {
    Bytes stream = kGoldenSetCurrents;
    stream[10] ^= 0x40;  // corrupt the payload
    stream.insert(stream.end(), kGoldenHeartbeat.begin(), kGoldenHeartbeat.end());
    Decoder d;
    std::vector<Frame> frames;
    d.feed(stream, frames);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].type, MessageType::Heartbeat);
    EXPECT_EQ(d.stats().crc_errors, 1u);
}

TEST(ProtocolV1, CutFrameFollowedByGoodFramesResynchronises) {
    Bytes stream(kGoldenSetCurrents.begin(), kGoldenSetCurrents.begin() + 12);  // cut
    for (int i = 0; i < 4; ++i) {
        stream.insert(stream.end(), kGoldenHeartbeat.begin(), kGoldenHeartbeat.end());
    }
    Decoder d;
    std::vector<Frame> frames;
    d.feed(stream, frames);
    // The cut frame claims 24 payload bytes and swallows the first heartbeats; once its CRC
    // fails the decoder rescans what it holds, so at most the swallowed ones are lost.
    EXPECT_GE(frames.size(), 2u);
    EXPECT_GE(d.stats().errors(), 1u);
}

TEST(ProtocolV1, OversizedLengthAndWrongVersionAreHeaderErrors) {
    Bytes bad{0xA5, 0x5A, 0x01, 0x00, 0x00, 0x02, 0xFF};  // length 255 > 64
    Bytes badVersion{0xA5, 0x5A, 0x02, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00};
    Decoder d;
    std::vector<Frame> frames;
    d.feed(bad, frames);
    d.feed(badVersion, frames);
    d.feed(kGoldenHeartbeat, frames);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(d.stats().header_errors, 2u);
}

TEST(ProtocolV1, RandomBytesNeverCrashAndGoodFramesStillDecode) {
    std::mt19937 rng(12345);
    std::uniform_int_distribution<int> byte(0, 255);
    Decoder d;
    std::vector<Frame> frames;
    std::size_t good_sent = 0;
    for (int round = 0; round < 2000; ++round) {
        Bytes noise(static_cast<std::size_t>(byte(rng) % 40));
        for (auto& b : noise)
            b = static_cast<std::uint8_t>(byte(rng));
        // Sprinkle sync words into the noise so the header paths are exercised too.
        if (!noise.empty() && round % 3 == 0)
            noise[0] = kSync0;
        if (noise.size() > 1 && round % 3 == 0)
            noise[1] = kSync1;
        d.feed(noise, frames);
        // Enough filler to flush any false frame the noise may have started (max frame size).
        const Bytes filler(kMaxFrameSize, 0x00);
        d.feed(filler, frames);
        d.feed(kGoldenHeartbeat, frames);
        ++good_sent;
    }
    std::size_t heartbeats = 0;
    for (const Frame& f : frames)
        heartbeats += f.type == MessageType::Heartbeat ? 1 : 0;
    // Random bytes pass a CRC-16 with probability ~1/65536 per candidate, so essentially every
    // heartbeat must survive, and the noise must show up as counted errors.
    EXPECT_EQ(heartbeats, good_sent);
    EXPECT_GT(d.stats().errors(), 1000u);
}

TEST(ProtocolV1, EncodesSetWaveformToTheGoldenBytes) {
    const auto payload = encodeWaveformInfo(goldenWaveform());
    ASSERT_TRUE(payload.has_value());
    EXPECT_EQ(payload->size(), kWaveformInfoSize);
    EXPECT_EQ(encodeFrame(9, MessageType::SetWaveform, *payload), kGoldenSetWaveform);
}

TEST(ProtocolV1, DecodesTheGoldenWaveformWithItsSigns) {
    Decoder d;
    std::vector<Frame> frames;
    d.feed(kGoldenSetWaveform, frames);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].type, MessageType::SetWaveform);
    const auto w = decodeWaveformInfo(frames[0].payload);
    ASSERT_TRUE(w.has_value());
    EXPECT_EQ(*w, goldenWaveform());
    EXPECT_EQ(w->coils[5].bias_mA, -1);  // sign-extended from FF FF FF
    EXPECT_EQ(std::string(toString(MessageType::SetWaveform)), "SET_WAVEFORM");
}

TEST(ProtocolV1, AWaveformTermBeyondInt24IsRefusedNotClipped) {
    WaveformInfo w = goldenWaveform();
    w.coils[2].sin_mA = kWaveformTermMax_mA + 1;
    EXPECT_FALSE(encodeWaveformInfo(w).has_value());
    w.coils[2].sin_mA = kWaveformTermMin_mA - 1;
    EXPECT_FALSE(encodeWaveformInfo(w).has_value());
    // Every int24 goes through and comes back, -2^23 included (what any 58 bytes decode to
    // re-encodes to them).
    w.coils[2].sin_mA = kWaveformTermMin_mA;
    const auto p = encodeWaveformInfo(w);
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(decodeWaveformInfo(*p)->coils[2].sin_mA, -8388608);
    EXPECT_FALSE(decodeWaveformInfo(std::span(p->data(), p->size() - 1)).has_value());
}

TEST(ProtocolV1, WaveformFrequencyAndPeak) {
    EXPECT_EQ(toMillihertz(2.5), 2500);
    EXPECT_EQ(toMillihertz(-0.0126), -13);
    EXPECT_EQ(toMillihertz(std::nan("")), 0);
    EXPECT_EQ(toMillihertz(1e12), 2147483647);
    EXPECT_DOUBLE_EQ(waveformPeak_mA({-100, 300, -400}), 600.0);
}

}  // namespace
