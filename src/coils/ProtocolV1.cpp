#include "microsteer/coils/ProtocolV1.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "LittleEndian.h"
#include "microsteer/coils/Crc.h"
#include "microsteer/core/CurrentEncoding.h"

namespace microsteer::coils::v1 {

const char* toString(MessageType type) {
    switch (type) {
        case MessageType::Hello:
            return "HELLO";
        case MessageType::SetCurrents:
            return "SET_CURRENTS";
        case MessageType::Arm:
            return "ARM";
        case MessageType::Disarm:
            return "DISARM";
        case MessageType::Heartbeat:
            return "HEARTBEAT";
        case MessageType::StatusRequest:
            return "STATUS_REQUEST";
        case MessageType::SetWaveform:
            return "SET_WAVEFORM";
        case MessageType::Ack:
            return "ACK";
        case MessageType::HelloReply:
            return "HELLO_REPLY";
        case MessageType::Status:
            return "STATUS";
        case MessageType::Nack:
            return "NACK";
    }
    return "UNKNOWN";
}

const char* toString(NackReason reason) {
    switch (reason) {
        case NackReason::UnknownType:
            return "unknown message type";
        case NackReason::BadLength:
            return "bad payload length";
        case NackReason::NotArmed:
            return "not armed";
        case NackReason::OverLimit:
            return "current beyond the amplifier's limit";
        case NackReason::Faulted:
            return "a fault is latched";
    }
    return "unknown reason";
}

bool appendFrame(std::vector<std::uint8_t>& out, std::uint16_t sequence, MessageType type,
                 std::span<const std::uint8_t> payload) {
    if (payload.size() > kMaxPayload)
        return false;
    const std::size_t start = out.size();
    out.push_back(kSync0);
    out.push_back(kSync1);
    out.push_back(kVersion);
    le::putU16(out, sequence);
    out.push_back(static_cast<std::uint8_t>(type));
    out.push_back(static_cast<std::uint8_t>(payload.size()));
    out.insert(out.end(), payload.begin(), payload.end());
    const std::span<const std::uint8_t> covered(out.data() + start + 2, out.size() - start - 2);
    le::putU16(out, crc16CcittFalse(covered));
    return true;
}

std::vector<std::uint8_t> encodeFrame(std::uint16_t sequence, MessageType type,
                                      std::span<const std::uint8_t> payload) {
    std::vector<std::uint8_t> out;
    out.reserve(kHeaderSize + payload.size() + kCrcSize);
    appendFrame(out, sequence, type, payload);
    return out;
}

namespace {
std::int32_t saturatedInt32(double value) {
    constexpr double lo = std::numeric_limits<std::int32_t>::min();
    constexpr double hi = std::numeric_limits<std::int32_t>::max();
    return static_cast<std::int32_t>(std::clamp(value, lo, hi));
}
}  // namespace

std::int32_t toMilliampsTowardZero(double current_A) {
    if (std::isnan(current_A))
        return 0;  // never put NaN on a coil
    // The quantised value is k/1000 to within an ulp: round() recovers k exactly.
    return saturatedInt32(
        std::round(quantiseTowardZero_A(CurrentEncoding::Milliamps, current_A) * 1000.0));
}

std::int32_t toNearestMilliamps(double current_A) {
    if (std::isnan(current_A))
        return 0;
    return saturatedInt32(std::round(current_A * 1000.0));
}

double fromMilliamps(std::int32_t current_mA) {
    return static_cast<double>(current_mA) / 1000.0;
}

std::vector<std::uint8_t> encodeHelloInfo(const HelloInfo& info) {
    std::vector<std::uint8_t> out;
    out.reserve(kHelloInfoSize);
    for (std::size_t i = 0; i < 16; ++i) {
        out.push_back(i < info.firmware_name.size()
                          ? static_cast<std::uint8_t>(info.firmware_name[i])
                          : std::uint8_t{0});
    }
    out.push_back(info.version_major);
    out.push_back(info.version_minor);
    out.push_back(info.version_patch);
    out.push_back(info.coil_count);
    for (const std::int32_t mA : info.max_current_mA)
        le::putI32(out, mA);
    le::putU16(out, info.watchdog_ms);
    return out;
}

std::optional<HelloInfo> decodeHelloInfo(std::span<const std::uint8_t> payload) {
    if (payload.size() != kHelloInfoSize)
        return std::nullopt;
    HelloInfo info;
    for (std::size_t i = 0; i < 16 && payload[i] != 0; ++i) {
        const char c = static_cast<char>(payload[i]);
        info.firmware_name.push_back((c >= 0x20 && c < 0x7F) ? c : '?');
    }
    info.version_major = payload[16];
    info.version_minor = payload[17];
    info.version_patch = payload[18];
    info.coil_count = payload[19];
    for (std::size_t i = 0; i < kCoilCount; ++i)
        info.max_current_mA[i] = le::getI32(payload, 20 + 4 * i);
    info.watchdog_ms = le::getU16(payload, 44);
    return info;
}

std::vector<std::uint8_t> encodeCurrents(const Milliamps6& currents_mA) {
    std::vector<std::uint8_t> out;
    out.reserve(4 * kCoilCount);
    for (const std::int32_t mA : currents_mA)
        le::putI32(out, mA);
    return out;
}

std::optional<Milliamps6> decodeCurrents(std::span<const std::uint8_t> payload) {
    if (payload.size() != 4 * kCoilCount)
        return std::nullopt;
    Milliamps6 mA{};
    for (std::size_t i = 0; i < kCoilCount; ++i)
        mA[i] = le::getI32(payload, 4 * i);
    return mA;
}

std::vector<std::uint8_t> encodeStatusInfo(const StatusInfo& info) {
    std::vector<std::uint8_t> out;
    out.reserve(kStatusInfoSize);
    for (const std::int32_t mA : info.measured_mA)
        le::putI32(out, mA);
    le::putU16(out, static_cast<std::uint16_t>(info.temperature_cC));
    le::putU32(out, info.fault_flags);
    le::putU16(out, info.last_applied_sequence);
    out.push_back(info.armed ? 1 : 0);
    return out;
}

std::optional<StatusInfo> decodeStatusInfo(std::span<const std::uint8_t> payload) {
    if (payload.size() != kStatusInfoSize || payload[32] > 1)
        return std::nullopt;
    StatusInfo info;
    for (std::size_t i = 0; i < kCoilCount; ++i)
        info.measured_mA[i] = le::getI32(payload, 4 * i);
    info.temperature_cC = static_cast<std::int16_t>(le::getU16(payload, 24));
    info.fault_flags = le::getU32(payload, 26);
    info.last_applied_sequence = le::getU16(payload, 30);
    info.armed = payload[32] == 1;
    return info;
}

namespace {

void putI24(std::vector<std::uint8_t>& out, std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    out.push_back(static_cast<std::uint8_t>(u & 0xFF));
    out.push_back(static_cast<std::uint8_t>((u >> 8) & 0xFF));
    out.push_back(static_cast<std::uint8_t>((u >> 16) & 0xFF));
}

std::int32_t getI24(std::span<const std::uint8_t> in, std::size_t at) {
    std::uint32_t u = static_cast<std::uint32_t>(in[at]) |
                      (static_cast<std::uint32_t>(in[at + 1]) << 8) |
                      (static_cast<std::uint32_t>(in[at + 2]) << 16);
    if ((u & 0x800000u) != 0)
        u |= 0xFF000000u;  // sign extension
    return static_cast<std::int32_t>(u);
}

bool fitsI24(std::int32_t v) {
    return v >= kWaveformTermMin_mA && v <= kWaveformTermMax_mA;
}

}  // namespace

std::optional<std::vector<std::uint8_t>> encodeWaveformInfo(const WaveformInfo& info) {
    std::vector<std::uint8_t> out;
    out.reserve(kWaveformInfoSize);
    le::putI32(out, info.frequency_mHz);
    for (const WaveformCoil& c : info.coils) {
        if (!fitsI24(c.bias_mA) || !fitsI24(c.cos_mA) || !fitsI24(c.sin_mA))
            return std::nullopt;
        putI24(out, c.bias_mA);
        putI24(out, c.cos_mA);
        putI24(out, c.sin_mA);
    }
    return out;
}

std::optional<WaveformInfo> decodeWaveformInfo(std::span<const std::uint8_t> payload) {
    if (payload.size() != kWaveformInfoSize)
        return std::nullopt;
    WaveformInfo info;
    info.frequency_mHz = le::getI32(payload, 0);
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        const std::size_t at = 4 + 9 * i;
        info.coils[i] = {getI24(payload, at), getI24(payload, at + 3), getI24(payload, at + 6)};
    }
    return info;
}

std::int32_t toMillihertz(double frequency_Hz) {
    if (std::isnan(frequency_Hz))
        return 0;
    return saturatedInt32(std::round(frequency_Hz * 1000.0));
}

double waveformPeak_mA(const WaveformCoil& coil) {
    return std::abs(static_cast<double>(coil.bias_mA)) +
           std::hypot(static_cast<double>(coil.cos_mA), static_cast<double>(coil.sin_mA));
}

std::vector<std::uint8_t> encodeAck(const AckInfo& info) {
    std::vector<std::uint8_t> out;
    le::putU16(out, info.sequence);
    out.push_back(static_cast<std::uint8_t>(info.type));
    return out;
}

std::optional<AckInfo> decodeAck(std::span<const std::uint8_t> payload) {
    if (payload.size() != 3)
        return std::nullopt;
    return AckInfo{le::getU16(payload, 0), static_cast<MessageType>(payload[2])};
}

std::vector<std::uint8_t> encodeNack(const NackInfo& info) {
    std::vector<std::uint8_t> out;
    le::putU16(out, info.sequence);
    out.push_back(static_cast<std::uint8_t>(info.type));
    out.push_back(static_cast<std::uint8_t>(info.reason));
    return out;
}

std::optional<NackInfo> decodeNack(std::span<const std::uint8_t> payload) {
    if (payload.size() != 4)
        return std::nullopt;
    return NackInfo{le::getU16(payload, 0), static_cast<MessageType>(payload[2]),
                    static_cast<NackReason>(payload[3])};
}

void Decoder::reset() {
    size_ = 0;
    in_garbage_ = false;
}

void Decoder::feed(std::span<const std::uint8_t> bytes, std::vector<Frame>& out) {
    for (const std::uint8_t b : bytes) {
        buffer_[size_++] = b;
        process(out);
    }
}

void Decoder::drop(std::size_t count) {
    std::memmove(buffer_.data(), buffer_.data() + count, size_ - count);
    size_ -= count;
}

void Decoder::dropGarbage() {
    if (!in_garbage_)
        ++stats_.garbage_runs;
    in_garbage_ = true;
    ++stats_.discarded_bytes;
    drop(1);
}

// Invariant on return: the buffer holds a proper prefix of a possible frame, so it never
// exceeds kMaxFrameSize and every byte is looked at a bounded number of times.
void Decoder::process(std::vector<Frame>& out) {
    while (size_ > 0) {
        if (buffer_[0] != kSync0) {
            dropGarbage();
            continue;
        }
        if (size_ < 2)
            return;
        if (buffer_[1] != kSync1) {
            dropGarbage();
            continue;
        }
        if (size_ < kHeaderSize)
            return;
        const std::uint8_t length = buffer_[6];
        if (buffer_[2] != kVersion || length > kMaxPayload) {
            ++stats_.header_errors;
            ++stats_.discarded_bytes;
            in_garbage_ = true;  // what follows is the rest of the bad frame, already counted
            drop(1);
            continue;
        }
        const std::size_t total = kHeaderSize + length + kCrcSize;
        if (size_ < total)
            return;
        const std::span<const std::uint8_t> all(buffer_.data(), total);
        const std::uint16_t received = le::getU16(all, kHeaderSize + length);
        if (crc16CcittFalse(all.subspan(2, kHeaderSize - 2 + length)) != received) {
            ++stats_.crc_errors;
            ++stats_.discarded_bytes;
            in_garbage_ = true;
            drop(1);
            continue;
        }
        Frame frame;
        frame.sequence = le::getU16(all, 3);
        frame.type = static_cast<MessageType>(buffer_[5]);
        frame.payload.assign(all.begin() + kHeaderSize, all.begin() + kHeaderSize + length);
        out.push_back(std::move(frame));
        ++stats_.frames_ok;
        in_garbage_ = false;
        drop(total);
    }
}

}  // namespace microsteer::coils::v1
