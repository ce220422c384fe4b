// The firmware's frame parser (amplifier/portable) against the host's decoder (coils_wire):
// two implementations of one protocol, which must find the same frames and count the same
// errors in any byte stream.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "microsteer/amplifier/portable/V1FrameParser.h"
#include "microsteer/coils/Crc.h"
#include "microsteer/coils/ProtocolV1.h"

namespace {

using namespace microsteer;
namespace portable = microsteer::amplifier::portable;
namespace v1 = microsteer::coils::v1;

struct Collect : portable::V1FrameSink {
    std::vector<v1::Frame> frames;
    void onFrame(const portable::V1Frame& f) override {
        v1::Frame copy;
        copy.sequence = f.sequence;
        copy.type = static_cast<v1::MessageType>(f.type);
        copy.payload.assign(f.payload, f.payload + f.length);
        frames.push_back(std::move(copy));
    }
};

TEST(PortableCrc, MatchesTheWireCodecsCrc) {
    const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    EXPECT_EQ(portable::crc16CcittFalse(check, sizeof check), 0x29B1);
    std::mt19937 rng(17001);
    for (int n = 0; n < 2000; ++n) {
        std::vector<std::uint8_t> bytes(rng() % 80);
        for (auto& b : bytes)
            b = static_cast<std::uint8_t>(rng());
        ASSERT_EQ(portable::crc16CcittFalse(bytes.data(), bytes.size()),
                  coils::crc16CcittFalse(bytes));
    }
}

// Random streams of valid frames, garbage, flipped bits, truncated frames and bad headers.
std::vector<std::uint8_t> randomStream(std::mt19937& rng) {
    std::vector<std::uint8_t> s;
    const int pieces = 1 + static_cast<int>(rng() % 12);
    for (int p = 0; p < pieces; ++p) {
        std::vector<std::uint8_t> payload(rng() % 3 == 0 ? 24 : rng() % 70 % 65);
        for (auto& b : payload)
            b = static_cast<std::uint8_t>(rng());
        auto frame = v1::encodeFrame(static_cast<std::uint16_t>(rng()),
                                     static_cast<v1::MessageType>(1 + rng() % 6), payload);
        switch (rng() % 6) {
            case 0:  // a bit flipped anywhere
                frame[rng() % frame.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
                break;
            case 1:  // cut short
                frame.resize(rng() % frame.size());
                break;
            case 2:  // a length beyond the maximum, or a wrong version
                frame[rng() % 2 == 0 ? 6 : 2] = static_cast<std::uint8_t>(65 + rng() % 190);
                break;
            case 3:  // garbage before it, sometimes with a stray sync byte
                for (unsigned g = rng() % 8; g > 0; --g)
                    s.push_back(rng() % 4 == 0 ? v1::kSync0 : static_cast<std::uint8_t>(rng()));
                break;
            default:
                break;
        }
        s.insert(s.end(), frame.begin(), frame.end());
    }
    return s;
}

TEST(PortableV1FrameParser, FindsTheSameFramesAndErrorsAsTheHostDecoder) {
    std::mt19937 rng(17002);
    std::uint64_t frames_seen = 0;
    std::uint64_t errors_seen = 0;
    for (int n = 0; n < 3000; ++n) {
        const std::vector<std::uint8_t> stream = randomStream(rng);
        v1::Decoder host;
        std::vector<v1::Frame> expected;
        host.feed(stream, expected);
        portable::V1FrameParser parser;
        Collect got;
        for (const std::uint8_t b : stream)
            parser.push(b, got);
        ASSERT_EQ(got.frames.size(), expected.size()) << "stream " << n;
        for (std::size_t i = 0; i < expected.size(); ++i) {
            EXPECT_EQ(got.frames[i].sequence, expected[i].sequence);
            EXPECT_EQ(got.frames[i].type, expected[i].type);
            EXPECT_EQ(got.frames[i].payload, expected[i].payload);
        }
        const auto& a = parser.stats();
        const auto& b = host.stats();
        ASSERT_EQ(a.frames_ok, b.frames_ok);
        ASSERT_EQ(a.crc_errors, b.crc_errors);
        ASSERT_EQ(a.header_errors, b.header_errors);
        ASSERT_EQ(a.garbage_runs, b.garbage_runs);
        ASSERT_EQ(a.discarded_bytes, b.discarded_bytes);
        frames_seen += a.frames_ok;
        errors_seen += a.errors();
    }
    // The streams did exercise both paths.
    EXPECT_GT(frames_seen, 5000u);
    EXPECT_GT(errors_seen, 5000u);
}

}  // namespace
