#pragma once
// microsteer protocol v1: the default link between the host and a six-channel amplifier.
// Pure functions over bytes (no I/O, no threads), shared by the host driver and the portable
// amplifier logic. docs/protocol.md documents every byte.
//
// Frame: A5 5A | version | seq (u16 LE) | type | length | payload[length] | CRC-16 (u16 LE)
// The CRC is CRC-16/CCITT-FALSE over version..end of payload (the sync word is excluded).
// Every multi-byte value is little-endian; currents are int32 milliamperes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "microsteer/core/Coils.h"

namespace microsteer::coils::v1 {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kVersion = 0x01;
inline constexpr std::size_t kHeaderSize = 7;  // sync(2) version(1) seq(2) type(1) length(1)
inline constexpr std::size_t kCrcSize = 2;
inline constexpr std::size_t kMaxPayload = 64;
inline constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;

enum class MessageType : std::uint8_t {
    Hello = 0x01,          // host -> amp, empty; answered by HelloReply
    SetCurrents = 0x02,    // host -> amp, 6 x int32 mA; answered by Ack/Nack
    Arm = 0x03,            // host -> amp, empty; answered by Ack/Nack
    Disarm = 0x04,         // host -> amp, empty; zeroes every coil; answered by Ack
    Heartbeat = 0x05,      // host -> amp, empty; feeds the watchdog; answered by Ack
    StatusRequest = 0x06,  // host -> amp, empty; answered by Status
    SetWaveform = 0x07,    // host -> amp, see WaveformInfo; answered by Ack/Nack
    Ack = 0x80,            // amp -> host: seq u16, type u8
    HelloReply = 0x81,     // amp -> host: see HelloInfo
    Status = 0x86,         // amp -> host: see StatusInfo
    Nack = 0x8F,           // amp -> host: seq u16, type u8, reason u8
};

enum class NackReason : std::uint8_t {
    UnknownType = 1,
    BadLength = 2,
    NotArmed = 3,   // SET_CURRENTS or SET_WAVEFORM while disarmed
    OverLimit = 4,  // a current (a waveform's peak) or a waveform's frequency beyond the
                    // amplifier's limit: the command is not applied
    Faulted = 5,    // ARM refused while a fault latches
};

const char* toString(MessageType type);
const char* toString(NackReason reason);

struct Frame {
    std::uint16_t sequence{0};
    MessageType type{MessageType::Hello};
    std::vector<std::uint8_t> payload;
};

// Appends one encoded frame to `out`. The payload must be at most kMaxPayload bytes (the
// encoder truncates nothing: a longer payload is a programming error and is refused).
bool appendFrame(std::vector<std::uint8_t>& out, std::uint16_t sequence, MessageType type,
                 std::span<const std::uint8_t> payload = {});
std::vector<std::uint8_t> encodeFrame(std::uint16_t sequence, MessageType type,
                                      std::span<const std::uint8_t> payload = {});

// Currents cross the wire as int32 milliamperes, saturated to int32, NaN as 0.
// A command or a limit (SET_CURRENTS, HELLO's maximum) goes toward zero, never away from it, so
// a current within a limit is within it on the wire (quantiseTowardZero_A, core/CurrentEncoding.h).
std::int32_t toMilliampsTowardZero(double current_A);
// A measurement (STATUS) goes to the nearest milliampere: it reports, it commands nothing.
std::int32_t toNearestMilliamps(double current_A);
double fromMilliamps(std::int32_t current_mA);

using Milliamps6 = std::array<std::int32_t, kCoilCount>;

struct HelloInfo {              // 46 bytes
    std::string firmware_name;  // at most 16 ASCII bytes, NUL-padded on the wire
    std::uint8_t version_major{0};
    std::uint8_t version_minor{0};
    std::uint8_t version_patch{0};
    std::uint8_t coil_count{0};
    Milliamps6 max_current_mA{};
    std::uint16_t watchdog_ms{0};
};
inline constexpr std::size_t kHelloInfoSize = 46;

struct StatusInfo {  // 33 bytes
    Milliamps6 measured_mA{};
    std::int16_t temperature_cC{0};  // centi-degrees Celsius
    std::uint32_t fault_flags{0};    // microsteer::coils::CoilFault bits
    std::uint16_t last_applied_sequence{0};
    bool armed{false};
};
inline constexpr std::size_t kStatusInfoSize = 33;

// SET_WAVEFORM: a field rotating at `frequency_mHz`, already turned into coil currents by the
// host, which the amplifier renders at its own update rate, phase-continuously from one
// waveform to the next (docs/protocol.md, "SET_WAVEFORM"): coil k carries
//     I_k = bias_mA + cos_mA · cos θ + sin_mA · sin θ,    θ advancing by 2π f dt.
struct WaveformCoil {
    std::int32_t bias_mA{0};
    std::int32_t cos_mA{0};
    std::int32_t sin_mA{0};
    bool operator==(const WaveformCoil&) const = default;
};
struct WaveformInfo {  // 58 bytes: f i32 mHz, then per coil bias, cos, sin as i24 mA
    std::int32_t frequency_mHz{0};
    std::array<WaveformCoil, kCoilCount> coils{};
    bool operator==(const WaveformInfo&) const = default;
};
inline constexpr std::size_t kWaveformInfoSize = 58;
// Each term crosses the wire as a signed 24-bit integer.
inline constexpr std::int32_t kWaveformTermMin_mA = -8388608;
inline constexpr std::int32_t kWaveformTermMax_mA = 8388607;

struct AckInfo {
    std::uint16_t sequence{0};
    MessageType type{MessageType::Hello};
};
struct NackInfo {
    std::uint16_t sequence{0};
    MessageType type{MessageType::Hello};
    NackReason reason{NackReason::UnknownType};
};

std::vector<std::uint8_t> encodeHelloInfo(const HelloInfo& info);
std::optional<HelloInfo> decodeHelloInfo(std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> encodeCurrents(const Milliamps6& currents_mA);
std::optional<Milliamps6> decodeCurrents(std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> encodeStatusInfo(const StatusInfo& info);
std::optional<StatusInfo> decodeStatusInfo(std::span<const std::uint8_t> payload);
// Empty when a term is outside [kWaveformTermMin_mA, kWaveformTermMax_mA] (nothing is
// clipped: that would turn the field).
std::optional<std::vector<std::uint8_t>> encodeWaveformInfo(const WaveformInfo& info);
std::optional<WaveformInfo> decodeWaveformInfo(std::span<const std::uint8_t> payload);
// A frequency on the wire: nearest millihertz, saturated to int32, NaN as 0.
std::int32_t toMillihertz(double frequency_Hz);
// The waveform's exact peak on one coil, |bias| + sqrt(cos² + sin²), in mA.
double waveformPeak_mA(const WaveformCoil& coil);
std::vector<std::uint8_t> encodeAck(const AckInfo& info);
std::optional<AckInfo> decodeAck(std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> encodeNack(const NackInfo& info);
std::optional<NackInfo> decodeNack(std::span<const std::uint8_t> payload);

struct DecoderStats {
    std::uint64_t frames_ok{0};
    std::uint64_t crc_errors{0};
    std::uint64_t header_errors{0};  // wrong version or a length beyond kMaxPayload
    std::uint64_t garbage_runs{0};   // runs of bytes that were not the start of a frame
    std::uint64_t discarded_bytes{0};
    std::uint64_t errors() const { return crc_errors + header_errors + garbage_runs; }
};

// Incremental decoder. Never trusts the input: it holds at most one frame's worth of bytes,
// and after any error it drops one byte and looks for the next sync word inside what it
// already holds, so a frame right after a corrupt one is still found.
class Decoder {
  public:
    void feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out);
    const DecoderStats& stats() const { return stats_; }
    void reset();

  private:
    void process(std::vector<Frame>& out);
    void drop(std::size_t count);
    void dropGarbage();

    std::array<std::uint8_t, kMaxFrameSize> buffer_{};
    std::size_t size_{0};
    bool in_garbage_{false};
    DecoderStats stats_{};
};

}  // namespace microsteer::coils::v1
