#include "microsteer/amplifier/AmplifierCore.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/CoilFaultText.h"

namespace microsteer::amplifier {

namespace v1 = coils::v1;
namespace st = coils::serialtransfer;

namespace {

std::string ms(std::chrono::microseconds d) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f ms", static_cast<double>(d.count()) / 1000.0);
    return buf;
}

constexpr std::uint32_t bit(coils::CoilFault f) {
    return static_cast<std::uint32_t>(f);
}

}  // namespace

AmplifierCore::AmplifierCore(AmplifierConfig config)
    : config_(std::move(config)), rng_(config_.seed), temperature_C_(config_.ambient_C) {
    if (config_.protocol == AmplifierProtocol::SerialTransfer)
        lab_firmware_.emplace(LabFirmwareKind::MainNewArduino);
    else if (config_.protocol == AmplifierProtocol::SerialTransferMain2)
        lab_firmware_.emplace(LabFirmwareKind::Main2);
}

void AmplifierCore::injectOvercurrentAt(Micros at, std::size_t channel) {
    overcurrent_at_ = at;
    overcurrent_channel_ = std::min(channel, kCoilCount - 1);
}

void AmplifierCore::injectOpenCoilAt(Micros at, std::size_t channel) {
    open_coil_at_ = at;
    open_coil_channel_ = std::min(channel, kCoilCount - 1);
}

void AmplifierCore::setDropEvery(std::uint32_t n) {
    drop_every_ = n;
}

std::uint64_t AmplifierCore::rxErrors() const {
    return config_.protocol == AmplifierProtocol::V1 ? v1_decoder_.stats().errors()
                                                     : st_decoder_.stats().errors();
}

std::vector<std::uint8_t> AmplifierCore::takeOutput() {
    std::vector<std::uint8_t> out;
    out.swap(output_);
    return out;
}

std::vector<AmplifierEvent> AmplifierCore::takeEvents() {
    std::vector<AmplifierEvent> out;
    out.swap(events_);
    return out;
}

void AmplifierCore::log(Micros at, AmplifierEventKind kind, std::string text) {
    events_.push_back({at, kind, std::move(text)});
}

bool AmplifierCore::dropThisOne() {
    ++valid_frames_;
    return drop_every_ != 0 && valid_frames_ % drop_every_ == 0;
}

bool AmplifierCore::withinLimits(const CoilCurrents_A& a) const {
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        if (!std::isfinite(a[i]) || std::abs(a[i]) > config_.max_current_A[i] + 1e-9)
            return false;
    }
    return true;
}

CoilCurrents_A AmplifierCore::measured_A() {
    CoilCurrents_A m = output_A_;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        m[i] += config_.noise_sigma_A * noise_(rng_);
        if (open_coil_at_ && now_ >= *open_coil_at_ && i == open_coil_channel_) {
            m[i] = config_.noise_sigma_A * noise_(rng_);  // no current flows in an open coil
        }
    }
    if (overcurrent_fired_)
        m[overcurrent_channel_] = 2.0 * config_.max_current_A[overcurrent_channel_];
    return m;
}

void AmplifierCore::zeroAll() {
    setpoint_A_ = {};
    output_A_ = {};
}

void AmplifierCore::receive(std::span<const std::uint8_t> bytes, Micros now) {
    now_ = now;
    if (config_.protocol == AmplifierProtocol::V1) {
        std::vector<v1::Frame> frames;
        v1_decoder_.feed(bytes, frames);
        for (const v1::Frame& f : frames) {
            if (dropThisOne())
                continue;
            handleV1(f, now);
        }
    } else {
        std::vector<st::Packet> packets;
        st_decoder_.feed(bytes, packets);
        for (const st::Packet& p : packets) {
            if (dropThisOne())
                continue;
            handleSerialTransfer(p, now);
        }
    }
}

void AmplifierCore::reply(std::uint16_t seq, v1::MessageType type,
                          std::span<const std::uint8_t> p) {
    v1::appendFrame(output_, seq, type, p);
}

void AmplifierCore::ack(const v1::Frame& f) {
    reply(f.sequence, v1::MessageType::Ack, v1::encodeAck({f.sequence, f.type}));
}

void AmplifierCore::nack(const v1::Frame& f, v1::NackReason reason) {
    reply(f.sequence, v1::MessageType::Nack, v1::encodeNack({f.sequence, f.type, reason}));
}

void AmplifierCore::handleV1(const v1::Frame& f, Micros now) {
    last_valid_ = now;
    auto needsEmpty = [&] {
        if (f.payload.empty())
            return true;
        nack(f, v1::NackReason::BadLength);
        return false;
    };
    switch (f.type) {
        case v1::MessageType::Hello: {
            if (!needsEmpty())
                return;
            v1::HelloInfo info;
            info.firmware_name = config_.firmware_name.substr(0, 16);
            info.version_major = config_.version_major;
            info.version_minor = config_.version_minor;
            info.version_patch = config_.version_patch;
            info.coil_count = static_cast<std::uint8_t>(kCoilCount);
            for (std::size_t i = 0; i < kCoilCount; ++i) {
                info.max_current_mA[i] = config_.hello_max_current_mA.value_or(
                    v1::toMilliampsTowardZero(config_.max_current_A[i]));
            }
            info.watchdog_ms = static_cast<std::uint16_t>(
                std::chrono::duration_cast<std::chrono::milliseconds>(config_.watchdog).count());
            reply(f.sequence, v1::MessageType::HelloReply, v1::encodeHelloInfo(info));
            log(now, AmplifierEventKind::Connected, "connected: HELLO from the host");
            connected_ = true;
            return;
        }
        case v1::MessageType::Arm:
            if (!needsEmpty())
                return;
            if (!armed_) {
                if (faults_ != 0) {
                    log(now, AmplifierEventKind::Armed,
                        "armed (latched faults " + coils::formatFaultFlags(faults_) + " cleared)");
                } else {
                    log(now, AmplifierEventKind::Armed, "armed");
                }
            }
            faults_ = 0;
            armed_ = true;
            ack(f);
            return;
        case v1::MessageType::Disarm:
            if (!needsEmpty())
                return;
            zeroAll();
            if (armed_)
                log(now, AmplifierEventKind::Disarmed, "disarmed: every coil zeroed");
            armed_ = false;
            ack(f);
            return;
        case v1::MessageType::Heartbeat:
            if (!needsEmpty())
                return;
            ack(f);
            return;
        case v1::MessageType::StatusRequest: {
            if (!needsEmpty())
                return;
            v1::StatusInfo s;
            const CoilCurrents_A m = measured_A();
            for (std::size_t i = 0; i < kCoilCount; ++i)
                s.measured_mA[i] = v1::toNearestMilliamps(m[i]);
            s.temperature_cC = static_cast<std::int16_t>(std::lround(temperature_C_ * 100.0));
            s.fault_flags = faults_;
            s.last_applied_sequence = last_applied_sequence_;
            s.armed = armed_;
            reply(f.sequence, v1::MessageType::Status, v1::encodeStatusInfo(s));
            return;
        }
        case v1::MessageType::SetCurrents: {
            const auto mA = v1::decodeCurrents(f.payload);
            if (!mA) {
                nack(f, v1::NackReason::BadLength);
                return;
            }
            if (!armed_) {
                nack(f, v1::NackReason::NotArmed);
                return;
            }
            CoilCurrents_A a{};
            for (std::size_t i = 0; i < kCoilCount; ++i)
                a[i] = v1::fromMilliamps((*mA)[i]);
            if (!withinLimits(a)) {
                nack(f, v1::NackReason::OverLimit);  // refused whole: never clip one coil
                return;
            }
            setpoint_A_ = a;
            last_applied_sequence_ = f.sequence;
            ack(f);
            return;
        }
        default:
            nack(f, v1::NackReason::UnknownType);
            return;
    }
}

void AmplifierCore::handleSerialTransfer(const st::Packet& p, Micros now) {
    last_valid_ = now;
    if (!connected_) {
        log(now, AmplifierEventKind::Connected, "connected: first command packet");
        connected_ = true;
    }
    lab_firmware_->receive(p.payload);  // any id, any length: the firmware checks neither
}

// One pass of the firmware's loop(): its duties become the coils' setpoints, and main_new
// sends its six readings when 20 ms have passed since the last (line 767).
void AmplifierCore::runLabFirmware(Micros now) {
    LabFirmware& fw = *lab_firmware_;
    fw.loop(static_cast<float>(static_cast<double>(now.count()) / 1e6));  // micros() / 1e6
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const auto& coil = coils::serialtransfer::kFirmwareCoils[k];
        setpoint_A_[coil.channel] =
            coil.sign * fw.coils()[k].signedFraction() * config_.full_scale_A[coil.channel];
    }
    if (fw.kind() != LabFirmwareKind::MainNewArduino)
        return;
    if (last_status_sent_ && now - *last_status_sent_ < config_.status_period)
        return;
    last_status_sent_ = now;
    const CoilCurrents_A firmware_order =
        coils::serialtransfer::firmwareOrderFromHostChannels(measured_A());
    CoilCurrents_A reported{};
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        reported[k] = fw.reportedCurrent_A(k, firmware_order[k],
                                           0.185 * config_.noise_sigma_A * noise_(rng_));
    }
    st::appendPacket(output_, 0, st::encodeMeasured(reported));
}

void AmplifierCore::tick(Micros now) {
    now_ = now;
    const Micros dt = last_tick_ ? now - *last_tick_ : Micros{0};
    last_tick_ = now;

    if (lab_firmware_)
        runLabFirmware(now);
    if (overcurrent_at_ && !overcurrent_fired_ && now >= *overcurrent_at_ && lab_firmware_) {
        overcurrent_fired_ = true;  // the firmware detects nothing: only its reading shows it
        log(now, AmplifierEventKind::Fault,
            "fault: overcurrent on coil " + std::to_string(overcurrent_channel_ + 1) +
                " (the firmware reports it and carries on)");
    }
    if (overcurrent_at_ && !overcurrent_fired_ && now >= *overcurrent_at_) {
        overcurrent_fired_ = true;
        faults_ |= bit(coils::CoilFault::Overcurrent);
        zeroAll();
        armed_ = false;
        log(now, AmplifierEventKind::Fault,
            "fault: overcurrent on coil " + std::to_string(overcurrent_channel_ + 1) +
                ": every coil zeroed, disarmed");
    }
    if (config_.protocol == AmplifierProtocol::V1 && armed_ && last_valid_ &&
        now - *last_valid_ >= config_.watchdog) {
        const Micros silent = now - *last_valid_;
        zeroAll();
        armed_ = false;
        faults_ |= bit(coils::CoilFault::WatchdogExpired);
        log(now, AmplifierEventKind::WatchdogZeroed,
            "watchdog zeroed every coil: no valid frame for " + ms(silent) +
                " (silent_us=" + std::to_string(silent.count()) + ")");
    }

    // Outputs follow the setpoints at the slew limit.
    const double max_step = config_.slew_A_per_s * std::chrono::duration<double>(dt).count();
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        const double delta = setpoint_A_[i] - output_A_[i];
        output_A_[i] += std::clamp(delta, -max_step, max_step);
        sum_sq += output_A_[i] * output_A_[i];
    }
    const double target_C = config_.ambient_C + config_.heating_C_per_A2 * sum_sq;
    const double alpha = std::min(1.0, std::chrono::duration<double>(dt).count() / 5.0);
    temperature_C_ += (target_C - temperature_C_) * alpha;

    const bool energised = sum_sq > 0.0;
    if (energised != energised_) {
        energised_ = energised;
        log(now, energised ? AmplifierEventKind::Energised : AmplifierEventKind::Zeroed,
            energised ? "coils energised" : "every coil at zero");
    }
}

}  // namespace microsteer::amplifier
