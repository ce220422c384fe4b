#include "microsteer/amplifier/portable/V1FrameParser.h"

namespace microsteer {
namespace amplifier {
namespace portable {

uint16_t crc16CcittFalse(const uint8_t* bytes, size_t count) {
    uint16_t crc = 0xFFFF;
    for (size_t i = 0; i < count; ++i) {
        crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(bytes[i]) << 8));
        for (int bit = 0; bit < 8; ++bit) {
            crc = (crc & 0x8000) != 0 ? static_cast<uint16_t>((crc << 1) ^ 0x1021)
                                      : static_cast<uint16_t>(crc << 1);
        }
    }
    return crc;
}

namespace {
uint16_t u16At(const uint8_t* p) {
    return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
}  // namespace

void V1FrameParser::push(uint8_t byte, V1FrameSink& sink) {
    buffer_[size_++] = byte;
    process(sink);
}

void V1FrameParser::drop(size_t count) {
    for (size_t i = count; i < size_; ++i)
        buffer_[i - count] = buffer_[i];
    size_ -= count;
}

void V1FrameParser::dropGarbage() {
    if (!in_garbage_)
        ++stats_.garbage_runs;
    in_garbage_ = true;
    ++stats_.discarded_bytes;
    drop(1);
}

// Invariant on return: the buffer holds a proper prefix of a possible frame, so it never
// exceeds kV1MaxFrameSize and every byte is looked at a bounded number of times.
void V1FrameParser::process(V1FrameSink& sink) {
    while (size_ > 0) {
        if (buffer_[0] != kV1Sync0) {
            dropGarbage();
            continue;
        }
        if (size_ < 2)
            return;
        if (buffer_[1] != kV1Sync1) {
            dropGarbage();
            continue;
        }
        if (size_ < kV1HeaderSize)
            return;
        const uint8_t length = buffer_[6];
        if (buffer_[2] != kV1Version || length > kV1MaxPayload) {
            ++stats_.header_errors;
            ++stats_.discarded_bytes;
            in_garbage_ = true;  // what follows is the rest of the bad frame, already counted
            drop(1);
            continue;
        }
        const size_t total = kV1HeaderSize + length + kV1CrcSize;
        if (size_ < total)
            return;
        const uint16_t received = u16At(buffer_ + kV1HeaderSize + length);
        if (crc16CcittFalse(buffer_ + 2, kV1HeaderSize - 2 + length) != received) {
            ++stats_.crc_errors;
            ++stats_.discarded_bytes;
            in_garbage_ = true;
            drop(1);
            continue;
        }
        frame_.sequence = u16At(buffer_ + 3);
        frame_.type = buffer_[5];
        frame_.length = length;
        for (size_t i = 0; i < length; ++i)
            frame_.payload[i] = buffer_[kV1HeaderSize + i];
        ++stats_.frames_ok;
        in_garbage_ = false;
        drop(total);
        sink.onFrame(frame_);
    }
}

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
