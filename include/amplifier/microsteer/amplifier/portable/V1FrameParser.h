#pragma once
// Protocol v1 frames out of a byte stream, on the amplifier's side (docs/protocol.md).
//
// This folder (amplifier/portable) is the amplifier logic that both the host's emulator and the
// ATmega2560 firmware (firmware/microsteer_mega) compile from the same files. Debian's avr-g++
// is GCC 5.4 with avr-libc and no C++ standard library, so everything here is C++14 using only
// <stdint.h> and <stddef.h>: no heap, no exceptions, no std::, no nested namespace definitions.
// `double` is 64-bit on the host and 32-bit on AVR (avr-gcc's double is float).
//
// The parser follows the same rules as the host's coils::v1::Decoder (which stays in the coil
// wire codecs, a library the firmware cannot compile): it never holds more than one frame's
// worth of bytes, and after any error it drops one byte and looks for the next sync word in
// what it already holds, so a frame right after a corrupt one is still found.

#include <stddef.h>
#include <stdint.h>

namespace microsteer {
namespace amplifier {
namespace portable {

constexpr uint8_t kV1Sync0 = 0xA5;
constexpr uint8_t kV1Sync1 = 0x5A;
constexpr uint8_t kV1Version = 0x01;
constexpr size_t kV1HeaderSize = 7;  // sync(2) version(1) seq(2) type(1) length(1)
constexpr size_t kV1CrcSize = 2;
constexpr size_t kV1MaxPayload = 64;
constexpr size_t kV1MaxFrameSize = kV1HeaderSize + kV1MaxPayload + kV1CrcSize;

// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final xor), bitwise.
uint16_t crc16CcittFalse(const uint8_t* bytes, size_t count);

struct V1Frame {
    uint16_t sequence;
    uint8_t type;  // coils::v1::MessageType's values
    uint8_t length;
    uint8_t payload[kV1MaxPayload];
};

struct V1ParserStats {
    uint32_t frames_ok;
    uint32_t crc_errors;
    uint32_t header_errors;  // wrong version or a length beyond kV1MaxPayload
    uint32_t garbage_runs;   // runs of bytes that were not the start of a frame
    uint32_t discarded_bytes;
    uint32_t errors() const { return crc_errors + header_errors + garbage_runs; }
};

// Receives each valid frame. Not deleted through this type, hence no virtual destructor (a
// virtual destructor would pull operator delete into the firmware).
class V1FrameSink {
  public:
    virtual void onFrame(const V1Frame& frame) = 0;

  protected:
    ~V1FrameSink() = default;
};

class V1FrameParser {
  public:
    // One byte in; every frame it completes goes to `sink` (a byte can complete more than one
    // when a corrupt header hid whole frames behind it).
    void push(uint8_t byte, V1FrameSink& sink);
    const V1ParserStats& stats() const { return stats_; }

  private:
    void process(V1FrameSink& sink);
    void drop(size_t count);
    void dropGarbage();

    uint8_t buffer_[kV1MaxFrameSize] = {};
    size_t size_ = 0;
    bool in_garbage_ = false;
    V1ParserStats stats_ = {};
    V1Frame frame_ = {};
};

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
