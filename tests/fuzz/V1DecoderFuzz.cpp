// Fuzz harness: protocol v1 as the host reads it from the amplifier. Arbitrary bytes go
// through the stream decoder (sync search, header check, CRC-16, resynchronisation) and every
// frame it accepts through the payload decoder the host driver uses for its type (V1Link).
// Beyond "no crash, no leak, no undefined behaviour", it checks:
//   - it gives the frames of its specification (a plain scan over the whole stream);
//   - the decoder's answer does not depend on how the bytes are split into reads;
//   - it holds less than one frame of the input back, and accounts for every other byte;
//   - after any garbage it resynchronises: a good frame that follows is found;
//   - an accepted frame re-encodes to a frame that decodes to itself, without errors;
//   - each accepted payload re-encodes to what it decoded from (HELLO: to a fixed point).

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "FuzzCheck.h"
#include "microsteer/coils/Crc.h"
#include "microsteer/coils/ProtocolV1.h"

namespace microsteer::coils::v1 {
namespace {

using fuzz::check;

struct Decoded {
    std::vector<Frame> frames;
    DecoderStats stats;
};

// Feeds the bytes in reads of the given sizes (cycled); {0} means all at once.
Decoded decodeInReads(std::span<const std::uint8_t> bytes, std::span<const std::size_t> reads) {
    Decoder decoder;
    Decoded d;
    std::size_t next = 0;
    for (std::size_t i = 0; next < bytes.size(); ++i) {
        const std::size_t want = reads[i % reads.size()];
        const std::size_t n = want == 0 ? bytes.size() : std::min(want, bytes.size() - next);
        decoder.feed(bytes.subspan(next, n), d.frames);
        next += n;
    }
    d.stats = decoder.stats();
    return d;
}

bool sameFrame(const Frame& a, const Frame& b) {
    return a.sequence == b.sequence && a.type == b.type && a.payload == b.payload;
}

bool sameDecoding(const Decoded& a, const Decoded& b) {
    if (a.frames.size() != b.frames.size())
        return false;
    for (std::size_t i = 0; i < a.frames.size(); ++i)
        if (!sameFrame(a.frames[i], b.frames[i]))
            return false;
    return a.stats.frames_ok == b.stats.frames_ok && a.stats.crc_errors == b.stats.crc_errors &&
           a.stats.header_errors == b.stats.header_errors &&
           a.stats.garbage_runs == b.stats.garbage_runs &&
           a.stats.discarded_bytes == b.stats.discarded_bytes;
}

bool sameHello(const HelloInfo& a, const HelloInfo& b) {
    return a.firmware_name == b.firmware_name && a.version_major == b.version_major &&
           a.version_minor == b.version_minor && a.version_patch == b.version_patch &&
           a.coil_count == b.coil_count && a.max_current_mA == b.max_current_mA &&
           a.watchdog_ms == b.watchdog_ms;
}

void checkReencodes(const Frame& frame) {
    check(frame.payload.size() <= kMaxPayload, "an accepted payload fits a frame");
    Decoder fresh;
    std::vector<Frame> again;
    fresh.feed(encodeFrame(frame.sequence, frame.type, frame.payload), again);
    check(again.size() == 1 && sameFrame(again[0], frame) && fresh.stats().errors() == 0,
          "an accepted frame re-encodes to a frame that decodes to itself");
}

// The payload decoders the host driver applies to an amplifier's frames, and the ones the
// amplifier applies to SET_CURRENTS and SET_WAVEFORM (all in the same library, all from the
// wire).
void checkPayload(const Frame& frame) {
    const std::span<const std::uint8_t> p(frame.payload);
    if (const auto hello = decodeHelloInfo(p)) {
        check(hello->firmware_name.size() <= 16, "a firmware name holds at most 16 bytes");
        for (const char c : hello->firmware_name)
            check(c >= 0x20 && c < 0x7F, "a firmware name is printable ASCII");
        const auto again = decodeHelloInfo(encodeHelloInfo(*hello));
        check(again && sameHello(*again, *hello), "a HELLO reply re-encodes to itself");
    }
    if (const auto status = decodeStatusInfo(p))
        check(encodeStatusInfo(*status) == frame.payload, "a STATUS re-encodes to its bytes");
    if (const auto ack = decodeAck(p))
        check(encodeAck(*ack) == frame.payload, "an ACK re-encodes to its bytes");
    if (const auto nack = decodeNack(p)) {
        check(encodeNack(*nack) == frame.payload, "a NACK re-encodes to its bytes");
        static_cast<void>(toString(nack->reason));
        static_cast<void>(toString(nack->type));
    }
    if (const auto currents = decodeCurrents(p))
        check(encodeCurrents(*currents) == frame.payload, "SET_CURRENTS re-encode to their bytes");
    if (const auto waveform = decodeWaveformInfo(p)) {
        const auto again = encodeWaveformInfo(*waveform);
        check(again && *again == frame.payload, "a SET_WAVEFORM re-encodes to its bytes");
        for (const WaveformCoil& c : waveform->coils)
            check(waveformPeak_mA(c) >= 0.0, "a waveform's peak is a magnitude");
    }
    static_cast<void>(toString(frame.type));
}

// The decoder's specification, written plainly over the whole stream: at each position a
// complete valid frame is taken whole, anything else drops one byte and the search goes on
// from the next one. Frames are returned with their position in the stream.
struct Placed {
    std::size_t start{0};
    Frame frame;
};

std::optional<Frame> frameAt(std::span<const std::uint8_t> s, std::size_t p) {
    if (s.size() - p < kHeaderSize + kCrcSize || s[p] != kSync0 || s[p + 1] != kSync1 ||
        s[p + 2] != kVersion || s[p + 6] > kMaxPayload)
        return std::nullopt;
    const std::size_t length = s[p + 6];
    if (s.size() - p < kHeaderSize + length + kCrcSize)
        return std::nullopt;
    const std::size_t crc_at = p + kHeaderSize + length;
    const auto crc = static_cast<std::uint16_t>(s[crc_at] | (s[crc_at + 1] << 8));
    if (crc16CcittFalse(s.subspan(p + 2, kHeaderSize - 2 + length)) != crc)
        return std::nullopt;
    Frame f;
    f.sequence = static_cast<std::uint16_t>(s[p + 3] | (s[p + 4] << 8));
    f.type = static_cast<MessageType>(s[p + 5]);
    f.payload.assign(s.begin() + static_cast<std::ptrdiff_t>(p + kHeaderSize),
                     s.begin() + static_cast<std::ptrdiff_t>(crc_at));
    return f;
}

std::vector<Placed> referenceDecode(std::span<const std::uint8_t> s) {
    std::vector<Placed> out;
    for (std::size_t p = 0; p < s.size();) {
        if (auto f = frameAt(s, p)) {
            const std::size_t size = kHeaderSize + f->payload.size() + kCrcSize;
            out.push_back({p, std::move(*f)});
            p += size;
        } else {
            ++p;
        }
    }
    return out;
}

// Followed by a quiet line (no sync word) long enough to complete any frame begun, the
// incremental decoder must give exactly the frames of the specification.
std::vector<Placed> checkMatchesTheSpecification(std::span<const std::uint8_t> bytes,
                                                 std::span<const std::size_t> reads) {
    std::vector<std::uint8_t> stream(bytes.begin(), bytes.end());
    stream.resize(stream.size() + kMaxFrameSize, 0x00);
    const std::vector<Placed> expected = referenceDecode(stream);
    const Decoded got = decodeInReads(stream, reads);
    bool same = got.frames.size() == expected.size();
    for (std::size_t i = 0; same && i < expected.size(); ++i)
        same = sameFrame(got.frames[i], expected[i].frame);
    check(same, "the decoder gives the frames of its specification");
    return expected;
}

// Resynchronisation: a good frame after any garbage is found, unless the garbage began a
// frame whose CRC happens to cover it (a collision: that frame then rightly spans it).
void checkFindsAFrameAfterGarbage(std::span<const std::uint8_t> garbage,
                                  std::span<const std::size_t> reads) {
    std::vector<std::uint8_t> stream(garbage.begin(), garbage.end());
    const std::size_t good_start = stream.size();
    appendFrame(stream, 0xBEEF, MessageType::Ack, encodeAck({0xBEEF, MessageType::Heartbeat}));
    bool found = false;
    for (const Placed& placed : checkMatchesTheSpecification(stream, reads)) {
        const std::size_t end = placed.start + kHeaderSize + placed.frame.payload.size() + kCrcSize;
        found =
            found || placed.start == good_start || (placed.start < good_start && end > good_start);
    }
    check(found, "a good frame after garbage is found");
}

}  // namespace
}  // namespace microsteer::coils::v1

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace microsteer::coils::v1;
    using microsteer::fuzz::check;
    const std::span<const std::uint8_t> bytes(data, size);

    static constexpr std::array<std::size_t, 1> kAtOnce{0};
    static constexpr std::array<std::size_t, 6> kUneven{3, 1, 7, 2, 64, 5};
    const Decoded whole = decodeInReads(bytes, kAtOnce);
    check(sameDecoding(whole, decodeInReads(bytes, kUneven)), "uneven reads decode as one read");
    checkMatchesTheSpecification(bytes, kAtOnce);
    checkFindsAFrameAfterGarbage(bytes, kUneven);

    std::size_t in_frames = 0;
    for (const Frame& frame : whole.frames) {
        in_frames += kHeaderSize + frame.payload.size() + kCrcSize;
        checkReencodes(frame);
        checkPayload(frame);
    }
    check(whole.stats.frames_ok == whole.frames.size(), "frames_ok counts the frames");
    check(in_frames + whole.stats.discarded_bytes <= size, "no byte is counted twice");
    check(size - in_frames - whole.stats.discarded_bytes < kMaxFrameSize,
          "the decoder holds back less than one frame");
    return 0;
}
