#pragma once
// Compatibility profiles for the lab's Arduino firmware (MaxSokolich/MicroRoboScopeFinal
// Arduino/main_new_arduino/main_new_arduino.ino, and the older main2.ino of
// MaxSokolich/Magnetoacoustic-Microrobotic-Manipulation-System), which speaks the
// SerialTransfer library's framing (PowerBroker2/SerialTransfer, Packet.cpp):
//
//   7E | packet id | overhead | length (1..254) | stuffed payload[length] | CRC-8 | 81
//
// Stuffing: the overhead byte is the index of the first 0x7E in the payload (0xFF if none);
// every 0x7E in the payload is replaced by the distance to the next 0x7E, the last one by 0.
// The CRC-8 (poly 0x9B, init 0) is computed over the *stuffed* payload. The payload is a
// sequence of little-endian float32 values. The firmware has NO watchdog: the host must send
// zeros itself on every stop (docs/protocol.md).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "microsteer/core/Coils.h"
#include "microsteer/core/Result.h"

namespace microsteer::coils::serialtransfer {

inline constexpr std::uint8_t kStartByte = 0x7E;
inline constexpr std::uint8_t kStopByte = 0x81;
inline constexpr std::size_t kPreambleSize = 4;   // start, id, overhead, length
inline constexpr std::size_t kPostambleSize = 2;  // crc, stop
inline constexpr std::size_t kMaxPayload = 0xFE;
inline constexpr std::size_t kMaxPacketSize = kPreambleSize + kMaxPayload + kPostambleSize;
inline constexpr std::uint32_t kDefaultBaud = 500000;  // main_new_arduino.ino line 241
inline constexpr std::uint32_t kMain2Baud = 115200;    // main2.ino line 133

struct Packet {
    std::uint8_t id{0};
    std::vector<std::uint8_t> payload;  // unstuffed
};

// Appends one packet; false (nothing appended) for an empty or oversized payload, which the
// library's own parser would reject.
bool appendPacket(std::vector<std::uint8_t>& out, std::uint8_t id,
                  std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> encodePacket(std::uint8_t id, std::span<const std::uint8_t> payload);

// The values a command packet can carry, in the firmware's vocabulary.
enum class Field : std::uint8_t {
    Amplitude,
    Bx,
    By,
    Bz,
    Alpha,
    Gamma,
    Frequency,
    Psi,
    Gradient,
    EqualField,
    FAcoustic,
    Coil1,
    Coil2,
    Coil3,
    Coil4,
    Coil5,
    Coil6,
    Zero,  // a slot the host always sends as 0.0f
};
inline constexpr std::size_t kFieldCount = 18;

const char* toString(Field field);

// Which Field sits in which float32 slot of the command payload.
struct Layout {
    std::vector<Field> fields;
    // [amplitude, Bx, By, Bz, alpha, gamma, f, psi, gradient, equal_field, f_acoustic,
    //  coil1..coil6]: 17 floats, 68 bytes, main_new_arduino's `action[17]` (lines 19, 538-555).
    static Layout standard();
    // [Bx, By, Bz, alpha, gamma, f, psi, f_acoustic, gradient, equal_field]: 10 floats, 40
    // bytes, main2's `action[10]` (main2.ino lines 18, 352-361; its line 362 reads an 11th
    // element past the end into a variable it never uses).
    static Layout main2();
    // Comma-separated names as printed by toString (case-insensitive), e.g. "coil1,coil2,..".
    static Result<Layout> parse(std::string_view text);
    std::string describe() const;
};

// Values per Field (indexed by the enum).
using FieldValues = std::array<float, kFieldCount>;

// The firmware's coils in its own order (main_new_arduino.ino lines 166-200, the same in
// main2): coil1 +Y, coil2 +X, coil3 -Y, coil4 -X, coil5 +Z, coil6 -Z, and the host channel
// (+x, -x, +y, -y, +z, -z) each one is. `sign` is the firmware's convention for a uniform
// field (lines 745-750: set1(By), set2(Bx), set3(-By), set4(-Bx), set5(Bz), set6(-Bz)): a
// positive duty on coil3 makes a -Y field, while a positive current on the host's -y channel
// makes a +y field (both coils of a pair add along their axis, docs/coils.md), so
// duty_coil3 = -current_-y / full scale.
struct FirmwareCoil {
    std::size_t channel;  // host channel index, 0..5
    double sign;          // +1 or -1
    const char* name;     // "coil1 (+Y)"
};
inline constexpr std::array<FirmwareCoil, kCoilCount> kFirmwareCoils{{
    {2, +1.0, "coil1 (+Y)"},
    {0, +1.0, "coil2 (+X)"},
    {3, -1.0, "coil3 (-Y)"},
    {1, -1.0, "coil4 (-X)"},
    {4, +1.0, "coil5 (+Z)"},
    {5, -1.0, "coil6 (-Z)"},
}};

// A current per host channel that makes duty 1 (the H-bridge at 100 %): positive and finite,
// or an Error naming `source` and the coil.
Result<void> validateFullScale(const CoilCurrents_A& full_scale_A, const std::string& source);

// main_new_arduino: the coil slots coil1..coil6 carry DUTY CYCLES in [-1, 1] (set1..set6
// constrain them, lines 338-339): duty_k = sign_k * current[channel_k] / full_scale[channel_k],
// rounded toward zero to float32 (never above the ratio it came from; NaN and infinity as 0).
// Every other slot stays 0, so the firmware drives the coils directly whenever any duty is
// nonzero (line 680) and computes zero from the zero field slots otherwise.
FieldValues dutiesForCurrents(const CoilCurrents_A& currents_A, const CoilCurrents_A& full_scale_A);

// main2: field-level slots only. Its uniform mode drives each pair with one duty (main2.ino
// lines 488-493: set2(Bx), set4(-Bx), ...), so Bx, By, Bz carry the pair's duty, the mean of
// the pair's two coils: exact for currents equal in a pair (the minimum-norm solution of any
// symmetric calibration), the nearest a pair-driven firmware can make otherwise.
FieldValues pairDutiesForCurrents(const CoilCurrents_A& currents_A,
                                  const CoilCurrents_A& full_scale_A);

// The firmware's six reported currents (its coil order, signed by its dirN) in host channels.
CoilCurrents_A hostChannelsFromFirmwareOrder(const CoilCurrents_A& firmware_order_A);
CoilCurrents_A firmwareOrderFromHostChannels(const CoilCurrents_A& host_A);

std::vector<std::uint8_t> encodeCommandPayload(const Layout& layout, const FieldValues& values);
std::optional<FieldValues> decodeCommandPayload(const Layout& layout,
                                                std::span<const std::uint8_t> payload);

// main_new_arduino's status: six float32 measured currents (24 bytes), in amperes, in the
// firmware's coil order (`struct current_data`, lines 107-114), sent every 20 ms on its own
// (lines 767-783), not in answer to a command. main2 never sends anything.
inline constexpr std::size_t kMeasuredPayloadSize = 4 * kCoilCount;
std::vector<std::uint8_t> encodeMeasured(const CoilCurrents_A& measured_A);
std::optional<CoilCurrents_A> decodeMeasured(std::span<const std::uint8_t> payload);

struct DecoderStats {
    std::uint64_t packets_ok{0};
    std::uint64_t crc_errors{0};
    std::uint64_t length_errors{0};    // length 0 or beyond 254
    std::uint64_t stop_errors{0};      // no 0x81 where it belongs
    std::uint64_t stuffing_errors{0};  // an overhead/stuffing chain that leaves the payload
    std::uint64_t garbage_runs{0};
    std::uint64_t discarded_bytes{0};
    std::uint64_t errors() const {
        return crc_errors + length_errors + stop_errors + stuffing_errors + garbage_runs;
    }
};

// Incremental, never trusts the input; same resynchronisation rule as protocol v1's decoder.
class Decoder {
  public:
    void feed(std::span<const std::uint8_t> bytes, std::vector<Packet>& out);
    const DecoderStats& stats() const { return stats_; }
    void reset();

  private:
    void process(std::vector<Packet>& out);
    void drop(std::size_t count);
    void dropAfterError(std::uint64_t& counter);

    std::array<std::uint8_t, kMaxPacketSize> buffer_{};
    std::size_t size_{0};
    bool in_garbage_{false};
    DecoderStats stats_{};
};

}  // namespace microsteer::coils::serialtransfer
