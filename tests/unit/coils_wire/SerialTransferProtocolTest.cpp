#include <gtest/gtest.h>

#include <cmath>

#include <random>
#include <vector>

#include "microsteer/coils/SerialTransferProtocol.h"

namespace {

using namespace microsteer::coils::serialtransfer;
using Bytes = std::vector<std::uint8_t>;

// Stuffing worked out by hand following the library's Packet.cpp: payload
// 01 7E 02 7E 7E 03 has its first 0x7E at index 1 (overhead 01); 7E@1 -> 2 (next at 3),
// 7E@3 -> 1 (next at 4), 7E@4 -> 0 (last). CRC-8/0x9B over the stuffed bytes 01 02 02 01 00 03
// is 0x41 (computed with a separate bitwise Python implementation).
const Bytes kPayloadWithStarts{0x01, 0x7E, 0x02, 0x7E, 0x7E, 0x03};
const Bytes kGoldenStuffed{0x7E, 0x05, 0x01, 0x06, 0x01, 0x02, 0x02, 0x01, 0x00, 0x03, 0x41, 0x81};

// The default 17-float command with coil1..6 = {1, -2, 0.5, 0, 0, 0.25} A, everything else 0;
// no 0x7E in the payload so the overhead byte is FF; CRC 0xF1.
// main_new_arduino, currents {1, -2, 0.5, 0, 0, 0.25} A on host channels (+x, -x, +y, -y, +z,
// -z) at a full scale of 4 A: the firmware's coil1 (+Y) = +0.5/4, coil2 (+X) = +1/4, coil3 (-Y)
// = -0/4, coil4 (-X) = -(-2)/4, coil5 (+Z) = 0, coil6 (-Z) = -0.25/4. Worked out with Python
// struct.pack('<f') and a bitwise CRC-8 (poly 0x9B), not with the encoder.
Bytes goldenCommand() {
    Bytes b{0x7E, 0x00, 0xFF, 0x44};
    b.insert(b.end(), 44, 0x00);  // 11 zero floats: amplitude .. f_acoustic
    const Bytes coils{0x00, 0x00, 0x00, 0x3E, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0x00,
                      0x00, 0x00, 0x00, 0x3F, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0xBD};
    b.insert(b.end(), coils.begin(), coils.end());
    b.push_back(0x4D);
    b.push_back(0x81);
    return b;
}

// main2, currents {1, 1, 0.5, 0.5, -0.25, -0.25} A at 4 A: Bx = 0.25, By = 0.125, Bz = -0.0625
// and seven zero floats (alpha .. equal_field), 40 bytes. Python as above.
const Bytes kGoldenMain2{0x7E, 0x00, 0xFF, 0x28, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0x3E,
                         0x00, 0x00, 0x80, 0xBD, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                         0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                         0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xFC, 0x81};

const microsteer::CoilCurrents_A kFourAmps{4.0, 4.0, 4.0, 4.0, 4.0, 4.0};

TEST(SerialTransfer, StuffsStartBytesLikeTheLibrary) {
    EXPECT_EQ(encodePacket(5, kPayloadWithStarts), kGoldenStuffed);
}

TEST(SerialTransfer, UnstuffsTheGoldenPacket) {
    Decoder d;
    std::vector<Packet> packets;
    d.feed(kGoldenStuffed, packets);
    ASSERT_EQ(packets.size(), 1u);
    EXPECT_EQ(packets[0].id, 5);
    EXPECT_EQ(packets[0].payload, kPayloadWithStarts);
}

TEST(SerialTransfer, DefaultLayoutCommandMatchesTheGoldenBytes) {
    const auto values = dutiesForCurrents({1.0, -2.0, 0.5, 0.0, 0.0, 0.25}, kFourAmps);
    const Bytes payload = encodeCommandPayload(Layout::standard(), values);
    EXPECT_EQ(payload.size(), 68u);
    EXPECT_EQ(encodePacket(0, payload), goldenCommand());
}

TEST(SerialTransfer, Main2CommandMatchesTheGoldenBytes) {
    const auto values = pairDutiesForCurrents({1.0, 1.0, 0.5, 0.5, -0.25, -0.25}, kFourAmps);
    const Bytes payload = encodeCommandPayload(Layout::main2(), values);
    EXPECT_EQ(payload.size(), 40u);
    EXPECT_EQ(encodePacket(0, payload), kGoldenMain2);
}

TEST(SerialTransfer, MeasuredCurrentsComeBackInHostChannels) {
    // The firmware reports coil1..coil6 (+Y, +X, -Y, -X, +Z, -Z), signed by its duty.
    const microsteer::CoilCurrents_A host = hostChannelsFromFirmwareOrder({0.5, 1.0, -0.5, 2.0, 0.25, -0.25});
    EXPECT_EQ(host, (microsteer::CoilCurrents_A{1.0, -2.0, 0.5, 0.5, 0.25, 0.25}));
    EXPECT_EQ(firmwareOrderFromHostChannels(host),
              (microsteer::CoilCurrents_A{0.5, 1.0, -0.5, 2.0, 0.25, -0.25}));
}

TEST(SerialTransfer, AFullScaleMustBePositiveAndFinite) {
    EXPECT_TRUE(validateFullScale(kFourAmps, "test").ok());
    const auto zero = validateFullScale({4.0, 4.0, 0.0, 4.0, 4.0, 4.0}, "coils.full_scale_A");
    ASSERT_FALSE(zero.ok());
    EXPECT_NE(zero.error().message.find("coils.full_scale_A"), std::string::npos);
    EXPECT_NE(zero.error().message.find("coil 2"), std::string::npos);
    EXPECT_FALSE(validateFullScale({4.0, 4.0, 4.0, 4.0, 4.0, -1.0}, "x").ok());
    EXPECT_FALSE(validateFullScale({4.0, 4.0, 4.0, 4.0, 4.0, std::nan("")}, "x").ok());
    EXPECT_FALSE(validateFullScale({4.0, 4.0, 4.0, 4.0, 4.0, INFINITY}, "x").ok());
}

TEST(SerialTransfer, LayoutParsesAndRefusesUnknownNames) {
    const auto l = Layout::parse("coil1, COIL2,zero,coil3");
    ASSERT_TRUE(l.ok());
    EXPECT_EQ(l->fields.size(), 4u);
    EXPECT_EQ(l->fields[2], Field::Zero);
    EXPECT_FALSE(Layout::parse("coil1,coil7").ok());
    EXPECT_EQ(Layout::standard().fields.size(), 17u);
    EXPECT_EQ(Layout::main2().describe(),
              "bx,by,bz,alpha,gamma,f,psi,f_acoustic,gradient,equal_field");
}

TEST(SerialTransfer, MeasuredCurrentsRoundTrip) {
    const auto m = decodeMeasured(encodeMeasured({0.5, -0.25, 0, 1, 2, 3}));
    ASSERT_TRUE(m);
    EXPECT_DOUBLE_EQ((*m)[1], -0.25);
    EXPECT_FALSE(decodeMeasured(Bytes(20, 0)));
}

TEST(SerialTransfer, EmptyAndOversizedPayloadsAreRefusedAtEncode) {
    EXPECT_TRUE(encodePacket(0, {}).empty());
    EXPECT_TRUE(encodePacket(0, Bytes(255, 1)).empty());
}

TEST(SerialTransfer, CorruptCrcStopAndStuffingAreCountedAndResynchronise) {
    Bytes badCrc = kGoldenStuffed;
    badCrc[10] ^= 1;
    Bytes badStop = kGoldenStuffed;
    badStop[11] = 0x00;
    Decoder d;
    std::vector<Packet> packets;
    d.feed(badCrc, packets);
    d.feed(badStop, packets);
    d.feed(kGoldenStuffed, packets);
    ASSERT_EQ(packets.size(), 1u);
    EXPECT_EQ(d.stats().crc_errors, 1u);
    EXPECT_EQ(d.stats().stop_errors, 1u);
}

TEST(SerialTransfer, StuffingChainLeavingThePayloadIsRejected) {
    // Build the packet with the encoder's CRC over a hand-made stuffed payload: 7E at index 0
    // claiming the next 0x7E is 200 bytes further, inside a 4-byte payload.
    Bytes stuffed{200, 0x01, 0x02, 0x03};
    Bytes pkt = encodePacket(0, stuffed);  // no 0x7E: overhead FF, CRC over these bytes
    ASSERT_FALSE(pkt.empty());
    pkt[2] = 0x00;  // overhead -> index 0 (CRC covers only the payload, so it still passes)
    Decoder d;
    std::vector<Packet> packets;
    d.feed(pkt, packets);
    EXPECT_TRUE(packets.empty());
    EXPECT_EQ(d.stats().stuffing_errors, 1u);
}

TEST(SerialTransfer, RandomBytesNeverCrashAndGoodPacketsStillDecode) {
    std::mt19937 rng(777);
    std::uniform_int_distribution<int> byte(0, 255);
    Decoder d;
    std::vector<Packet> packets;
    const int rounds = 1500;
    for (int round = 0; round < rounds; ++round) {
        Bytes noise(static_cast<std::size_t>(byte(rng) % 60));
        for (auto& b : noise)
            b = static_cast<std::uint8_t>(byte(rng));
        if (!noise.empty() && round % 2 == 0)
            noise[0] = kStartByte;
        d.feed(noise, packets);
        d.feed(Bytes(kMaxPacketSize, 0x00), packets);  // flush a false start
        d.feed(kGoldenStuffed, packets);
    }
    std::size_t good = 0;
    for (const Packet& p : packets)
        good += (p.id == 5 && p.payload == kPayloadWithStarts) ? 1 : 0;
    // CRC-8 lets 1 in 256 random candidates through, so allow a few false packets but require
    // (almost) every good one: a lost good packet would mean a resync bug.
    EXPECT_GE(good, static_cast<std::size_t>(rounds - 5));
    EXPECT_GT(d.stats().errors(), 500u);
}

}  // namespace
