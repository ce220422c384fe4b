#include "microsteer/amplifier/portable/V1Peer.h"

namespace microsteer {
namespace amplifier {
namespace portable {

namespace {

// coils::v1::MessageType and NackReason values (AmplifierCore.cpp static_asserts they match).
enum : uint8_t {
    kHello = 0x01,
    kSetCurrents = 0x02,
    kArm = 0x03,
    kDisarm = 0x04,
    kHeartbeat = 0x05,
    kStatusRequest = 0x06,
    kSetWaveform = 0x07,
    kAck = 0x80,
    kHelloReply = 0x81,
    kStatus = 0x86,
    kNack = 0x8F,
};
enum : uint8_t { kUnknownType = 1, kBadLength = 2, kNotArmed = 3, kOverLimit = 4 };

constexpr uint8_t kHelloInfoSize = 46;
constexpr uint8_t kStatusInfoSize = 33;
// SET_WAVEFORM: frequency i32 mHz, then per coil bias, cos, sin as i24 mA (docs/protocol.md).
constexpr uint8_t kWaveformInfoSize = 4 + 9 * kCoils;

uint8_t* putU16(uint8_t* p, uint16_t v) {
    p[0] = static_cast<uint8_t>(v & 0xFF);
    p[1] = static_cast<uint8_t>(v >> 8);
    return p + 2;
}

uint8_t* putU32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i)
        p[i] = static_cast<uint8_t>((v >> (8 * i)) & 0xFF);
    return p + 4;
}

int32_t i32At(const uint8_t* p) {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i)
        v |= static_cast<uint32_t>(p[i]) << (8 * i);
    return static_cast<int32_t>(v);
}

// A little-endian two's-complement 24-bit integer, sign-extended.
int32_t i24At(const uint8_t* p) {
    uint32_t v = static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
                 (static_cast<uint32_t>(p[2]) << 16);
    if ((v & 0x800000u) != 0)
        v |= 0xFF000000u;
    return static_cast<int32_t>(v);
}

}  // namespace

V1Peer::V1Peer(const V1PeerConfig& config, V1PeerIo& io) : config_(config), io_(io) {
    for (size_t i = 0; i < kCoils; ++i)
        limit_A_[i] = static_cast<double>(config_.limit_mA[i]) / 1000.0;
}

void V1Peer::receive(const uint8_t* bytes, size_t count, int64_t now_us) {
    receive_now_us_ = now_us;
    for (size_t i = 0; i < count; ++i)
        parser_.push(bytes[i], *this);
}

void V1Peer::onFrame(const V1Frame& frame) {
    handle(frame, receive_now_us_);
}

void V1Peer::reply(uint16_t sequence, uint8_t type, const uint8_t* payload, uint8_t length) {
    uint8_t out[kV1MaxFrameSize];
    out[0] = kV1Sync0;
    out[1] = kV1Sync1;
    out[2] = kV1Version;
    putU16(out + 3, sequence);
    out[5] = type;
    out[6] = length;
    for (uint8_t i = 0; i < length; ++i)
        out[kV1HeaderSize + i] = payload[i];
    putU16(out + kV1HeaderSize + length, crc16CcittFalse(out + 2, kV1HeaderSize - 2 + length));
    io_.write(out, kV1HeaderSize + length + kV1CrcSize);
}

void V1Peer::ack(const V1Frame& f) {
    uint8_t p[3];
    putU16(p, f.sequence);
    p[2] = f.type;
    reply(f.sequence, kAck, p, sizeof p);
}

void V1Peer::nack(const V1Frame& f, uint8_t reason) {
    uint8_t p[4];
    putU16(p, f.sequence);
    p[2] = f.type;
    p[3] = reason;
    reply(f.sequence, kNack, p, sizeof p);
}

void V1Peer::zeroAll() {
    waveform_.stop();
    for (size_t i = 0; i < kCoils; ++i) {
        setpoint_A_[i] = 0.0;
        output_A_[i] = 0.0;
    }
}

void V1Peer::latchFault(uint32_t flags) {
    faults_ |= flags;
    zeroAll();
    armed_ = false;
}

void V1Peer::setSetpoints_A(const double setpoint_A[kCoils]) {
    waveform_.stop();
    for (size_t i = 0; i < kCoils; ++i)
        setpoint_A_[i] = setpoint_A[i];
}

void V1Peer::hello(const V1Frame& f) {
    uint8_t p[kHelloInfoSize] = {};
    for (size_t i = 0; i < 16 && config_.firmware_name[i] != '\0'; ++i)
        p[i] = static_cast<uint8_t>(config_.firmware_name[i]);
    p[16] = config_.version_major;
    p[17] = config_.version_minor;
    p[18] = config_.version_patch;
    p[19] = static_cast<uint8_t>(kCoils);
    uint8_t* q = p + 20;
    for (size_t i = 0; i < kCoils; ++i)
        q = putU32(q, static_cast<uint32_t>(config_.hello_max_current_mA[i]));
    putU16(q, static_cast<uint16_t>(config_.watchdog_us / 1000));
    reply(f.sequence, kHelloReply, p, sizeof p);
}

void V1Peer::status(const V1Frame& f) {
    int32_t measured_mA[kCoils] = {};
    int16_t temperature_cC = 0;
    io_.measure(measured_mA, temperature_cC);
    uint8_t p[kStatusInfoSize];
    uint8_t* q = p;
    for (size_t i = 0; i < kCoils; ++i)
        q = putU32(q, static_cast<uint32_t>(measured_mA[i]));
    q = putU16(q, static_cast<uint16_t>(temperature_cC));
    q = putU32(q, faults_);
    q = putU16(q, last_applied_sequence_);
    *q = armed_ ? 1 : 0;
    reply(f.sequence, kStatus, p, sizeof p);
}

void V1Peer::setCurrents(const V1Frame& f) {
    if (f.length != 4 * kCoils) {
        nack(f, kBadLength);
        return;
    }
    if (!armed_) {
        nack(f, kNotArmed);
        return;
    }
    int32_t mA[kCoils];
    for (size_t i = 0; i < kCoils; ++i) {
        mA[i] = i32At(f.payload + 4 * i);
        const int64_t magnitude = mA[i] < 0 ? -static_cast<int64_t>(mA[i]) : mA[i];
        if (magnitude > config_.limit_mA[i]) {
            nack(f, kOverLimit);  // refused whole: clipping one coil would turn the field
            return;
        }
    }
    waveform_.stop();  // a command replaces the waveform
    for (size_t i = 0; i < kCoils; ++i)
        setpoint_A_[i] = static_cast<double>(mA[i]) / 1000.0;
    last_applied_sequence_ = f.sequence;
    ack(f);
}

void V1Peer::setWaveform(const V1Frame& f) {
    if (f.length != kWaveformInfoSize) {
        nack(f, kBadLength);
        return;
    }
    if (!armed_) {
        nack(f, kNotArmed);
        return;
    }
    Waveform w;
    w.frequency_mHz = i32At(f.payload);
    const int64_t f_mHz = w.frequency_mHz;
    if (f_mHz > config_.waveform_max_frequency_mHz || -f_mHz > config_.waveform_max_frequency_mHz) {
        nack(f, kOverLimit);
        return;
    }
    for (size_t i = 0; i < kCoils; ++i) {
        const uint8_t* p = f.payload + 4 + 9 * i;
        w.coil[i].bias_mA = i24At(p);
        w.coil[i].cos_mA = i24At(p + 3);
        w.coil[i].sin_mA = i24At(p + 6);
        if (!waveformPeakWithin(w.coil[i], config_.limit_mA[i])) {
            nack(f, kOverLimit);  // refused whole, as SET_CURRENTS: the field would turn
            return;
        }
    }
    waveform_.play(w);  // continues the phase of a waveform already playing
    last_applied_sequence_ = f.sequence;
    ack(f);
}

void V1Peer::handle(const V1Frame& f, int64_t now_us) {
    has_last_valid_ = true;
    last_valid_us_ = now_us;
    const bool is_command = f.type == kSetCurrents || f.type == kSetWaveform;
    if (!is_command && f.type >= kHello && f.type <= kStatusRequest && f.length != 0) {
        nack(f, kBadLength);  // every message but SET_CURRENTS and SET_WAVEFORM is empty
        return;
    }
    switch (f.type) {
        case kHello:
            hello(f);
            io_.onEvent(PeerEvent::Connected, now_us, 0);
            return;
        case kArm:
            if (!armed_)
                io_.onEvent(PeerEvent::Armed, now_us, faults_);
            faults_ = 0;
            armed_ = true;
            ack(f);
            return;
        case kDisarm:
            zeroAll();
            if (armed_)
                io_.onEvent(PeerEvent::Disarmed, now_us, 0);
            armed_ = false;
            ack(f);
            return;
        case kHeartbeat:
            ack(f);
            return;
        case kStatusRequest:
            status(f);
            return;
        case kSetCurrents:
            setCurrents(f);
            return;
        case kSetWaveform:
            if (config_.understands_waveform)
                setWaveform(f);
            else
                nack(f, kUnknownType);
            return;
        default:
            nack(f, kUnknownType);
            return;
    }
}

void V1Peer::tick(int64_t now_us) {
    const int64_t dt_us = has_last_tick_ ? now_us - last_tick_us_ : 0;
    has_last_tick_ = true;
    last_tick_us_ = now_us;

    if (armed_ && has_last_valid_ && now_us - last_valid_us_ >= config_.watchdog_us) {
        const int64_t silent_us = now_us - last_valid_us_;
        latchFault(kFaultWatchdogExpired);
        io_.onEvent(PeerEvent::WatchdogZeroed, now_us, silent_us);
    }

    // A waveform's next sample becomes the setpoints, inside the limits: its peak was checked
    // exactly, so this only trims the last bit of rounding of cos and sin.
    if (waveform_.playing()) {
        waveform_.advance(dt_us);
        for (size_t i = 0; i < kCoils; ++i) {
            double a = waveform_.current_A(i);
            if (a > limit_A_[i])
                a = limit_A_[i];
            else if (a < -limit_A_[i])
                a = -limit_A_[i];
            setpoint_A_[i] = a;
        }
    }

    // Outputs follow the setpoints at the slew limit.
    const double max_step = config_.slew_A_per_s * (static_cast<double>(dt_us) / 1000000.0);
    double sum_sq = 0.0;
    for (size_t i = 0; i < kCoils; ++i) {
        double delta = setpoint_A_[i] - output_A_[i];
        if (delta < -max_step)
            delta = -max_step;
        else if (max_step < delta)
            delta = max_step;
        output_A_[i] += delta;
        sum_sq += output_A_[i] * output_A_[i];
    }
    const bool energised = sum_sq > 0.0;
    if (energised != energised_) {
        energised_ = energised;
        io_.onEvent(energised ? PeerEvent::Energised : PeerEvent::Zeroed, now_us, 0);
    }
}

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
