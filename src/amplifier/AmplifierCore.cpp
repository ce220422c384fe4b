#include "microsteer/amplifier/AmplifierCore.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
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

// The portable peer spells the protocol's numbers out itself (the firmware cannot include the
// wire codecs); these are the ones that must agree with them.
static_assert(portable::kV1MaxPayload == v1::kMaxPayload);
static_assert(portable::kV1MaxFrameSize == v1::kMaxFrameSize);
static_assert(portable::kCoils == kCoilCount);
static_assert(portable::kFaultOvercurrent == bit(coils::CoilFault::Overcurrent));
static_assert(portable::kFaultWatchdogExpired == bit(coils::CoilFault::WatchdogExpired));

// The largest whole milliampere m with m / 1000 <= max_A + 1e-9: the integer form of the
// limit check this class made in amperes before the peer became portable.
std::int32_t limitMilliamps(double max_A) {
    constexpr std::int32_t kTop = std::numeric_limits<std::int32_t>::max();
    if (std::isnan(max_A) || max_A >= kTop / 1000.0)
        return kTop;  // NaN compared false: nothing was ever above it
    if (max_A < 0.0)
        return -1;  // every command is above a negative limit, zero included
    const double allowed_A = max_A + 1e-9;
    auto m = static_cast<std::int32_t>(std::floor(allowed_A * 1000.0));
    while (static_cast<double>(m) / 1000.0 > allowed_A)
        --m;
    while (m < kTop && static_cast<double>(m + 1) / 1000.0 <= allowed_A)
        ++m;
    return m;
}

portable::V1PeerConfig peerConfig(const AmplifierConfig& c) {
    portable::V1PeerConfig p{};
    const std::string name = c.firmware_name.substr(0, 16);
    std::copy(name.begin(), name.end(), p.firmware_name);
    p.version_major = c.version_major;
    p.version_minor = c.version_minor;
    p.version_patch = c.version_patch;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        p.limit_mA[i] = limitMilliamps(c.max_current_A[i]);
        p.hello_max_current_mA[i] =
            c.hello_max_current_mA.value_or(v1::toMilliampsTowardZero(c.max_current_A[i]));
    }
    p.watchdog_us = c.watchdog.count();
    p.slew_A_per_s = c.slew_A_per_s;
    const double max_mHz = std::round(c.waveform_max_frequency_Hz * 1000.0);
    p.waveform_max_frequency_mHz = std::isnan(max_mHz) || max_mHz < 0.0
                                       ? 0
                                       : static_cast<std::int32_t>(std::min(max_mHz, 2e9));
    p.understands_waveform = c.understands_waveform;
    return p;
}

}  // namespace

AmplifierCore::AmplifierCore(AmplifierConfig config)
    : config_(std::move(config))
    , peer_(peerConfig(config_), peer_io_)
    , rng_(config_.seed)
    , temperature_C_(config_.ambient_C) {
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
    return config_.protocol == AmplifierProtocol::V1 ? v1_parser_.stats().errors()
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

CoilCurrents_A AmplifierCore::output_A() const {
    CoilCurrents_A out{};
    for (std::size_t i = 0; i < kCoilCount; ++i)
        out[i] = peer_.output_A(i);
    return out;
}

CoilCurrents_A AmplifierCore::measured_A() {
    CoilCurrents_A m = output_A();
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

void AmplifierCore::receive(std::span<const std::uint8_t> bytes, Micros now) {
    now_ = now;
    if (config_.protocol == AmplifierProtocol::V1) {
        for (const std::uint8_t b : bytes)
            v1_parser_.push(b, frame_gate_);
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

void AmplifierCore::FrameGate::onFrame(const portable::V1Frame& frame) {
    if (core_.dropThisOne())
        return;
    if (core_.holdArm(frame))
        return;
    core_.peer_.handle(frame, core_.now_.count());
    if (frame.type == static_cast<std::uint8_t>(v1::MessageType::SetWaveform)) {
        core_.logWaveform(frame, core_.peer_.waveformPlaying() &&
                                     core_.peer_.lastAppliedSequence() == frame.sequence);
    }
    core_.noteWaveformStopped();
}

bool AmplifierCore::holdArm(const portable::V1Frame& frame) {
    if (config_.arm_reply_delay <= Micros{0})
        return false;
    if (frame.type == static_cast<std::uint8_t>(v1::MessageType::Disarm) && held_arm_) {
        held_arm_.reset();
        log(now_, AmplifierEventKind::Disarmed, "ARM cancelled by DISARM before it was acted on");
        return false;
    }
    if (frame.type != static_cast<std::uint8_t>(v1::MessageType::Arm) || peer_.armed())
        return false;
    if (!held_arm_) {
        held_arm_due_ = now_ + config_.arm_reply_delay;
        log(now_, AmplifierEventKind::Refused,
            "ARM held for " + ms(config_.arm_reply_delay) + " (a slow amplifier)");
    }
    held_arm_ = frame;  // the newest resend: the sequence the host waits for
    return true;
}

void AmplifierCore::releaseHeldArm(Micros now) {
    if (!held_arm_ || now < held_arm_due_)
        return;
    const portable::V1Frame arm = *held_arm_;
    held_arm_.reset();
    peer_.handle(arm, now.count());  // arms and acknowledges now
}

void AmplifierCore::noteWaveformStopped() {
    const bool playing = peer_.waveformPlaying();
    if (waveform_was_playing_ && !playing)
        log(now_, AmplifierEventKind::Waveform, "waveform stopped");
    waveform_was_playing_ = playing;
}

// One line per SET_WAVEFORM, so a test can count what the host sent and see what was refused.
void AmplifierCore::logWaveform(const portable::V1Frame& frame, bool accepted) {
    if (!accepted) {
        log(now_, AmplifierEventKind::Refused,
            config_.understands_waveform
                ? "SET_WAVEFORM refused (seq " + std::to_string(frame.sequence) + ")"
                : "SET_WAVEFORM refused: unknown type (a protocol 1.0 amplifier), seq " +
                      std::to_string(frame.sequence));
        return;
    }
    const auto& w = peer_.waveform();
    log(now_, AmplifierEventKind::Waveform,
        "waveform playing: " + std::to_string(w.frequency_mHz()) + " mHz (seq " +
            std::to_string(frame.sequence) + ")");
}

void AmplifierCore::PeerIo::write(const std::uint8_t* bytes, std::size_t count) {
    core_.output_.insert(core_.output_.end(), bytes, bytes + count);
}

void AmplifierCore::PeerIo::measure(std::int32_t measured_mA[portable::kCoils],
                                    std::int16_t& temperature_cC) {
    const CoilCurrents_A m = core_.measured_A();
    for (std::size_t i = 0; i < kCoilCount; ++i)
        measured_mA[i] = v1::toNearestMilliamps(m[i]);
    temperature_cC = static_cast<std::int16_t>(std::lround(core_.temperature_C_ * 100.0));
}

void AmplifierCore::PeerIo::onEvent(portable::PeerEvent event, std::int64_t at_us,
                                    std::int64_t value) {
    const Micros at{at_us};
    switch (event) {
        case portable::PeerEvent::Connected:
            core_.log(at, AmplifierEventKind::Connected, "connected: HELLO from the host");
            core_.connected_ = true;
            return;
        case portable::PeerEvent::Armed:
            core_.log(at, AmplifierEventKind::Armed,
                      value != 0 ? "armed (latched faults " +
                                       coils::formatFaultFlags(static_cast<std::uint32_t>(value)) +
                                       " cleared)"
                                 : std::string("armed"));
            return;
        case portable::PeerEvent::Disarmed:
            core_.log(at, AmplifierEventKind::Disarmed, "disarmed: every coil zeroed");
            return;
        case portable::PeerEvent::WatchdogZeroed:
            core_.log(at, AmplifierEventKind::WatchdogZeroed,
                      "watchdog zeroed every coil: no valid frame for " + ms(Micros{value}) +
                          " (silent_us=" + std::to_string(value) + ")");
            return;
        case portable::PeerEvent::Energised:
            core_.log(at, AmplifierEventKind::Energised, "coils energised");
            return;
        case portable::PeerEvent::Zeroed:
            core_.log(at, AmplifierEventKind::Zeroed, "every coil at zero");
            return;
    }
}

void AmplifierCore::handleSerialTransfer(const st::Packet& p, Micros now) {
    if (!connected_) {
        log(now, AmplifierEventKind::Connected, "connected: first command packet");
        connected_ = true;
    }
    lab_firmware_->receive(p.payload);  // any id, any length: the firmware checks neither
    if (config_.log_slot_changes)
        monitorSlots(p, now);
}

void AmplifierCore::monitorSlots(const st::Packet& p, Micros now) {
    if (p.payload == last_slots_)
        return;
    last_slots_ = p.payload;
    std::string text = "slots:";
    for (std::size_t i = 0; i < lab_firmware_->actionCount(); ++i) {
        std::array<char, 24> v{};
        std::snprintf(v.data(), v.size(), " %.9g", static_cast<double>(lab_firmware_->action(i)));
        text += v.data();
    }
    log(now, AmplifierEventKind::Monitor, std::move(text));
}

void AmplifierCore::monitorCoilOutputs(Micros now) {
    if (last_coil_log_ && now - *last_coil_log_ < *config_.coil_log_period)
        return;
    last_coil_log_ = now;
    const CoilCurrents_A out = output_A();
    std::array<char, 160> text{};
    std::snprintf(text.data(), text.size(), "coil outputs A: %.6f %.6f %.6f %.6f %.6f %.6f", out[0],
                  out[1], out[2], out[3], out[4], out[5]);
    log(now, AmplifierEventKind::Monitor, text.data());
}

// One pass of the firmware's loop(): its duties become the coils' setpoints, and main_new
// sends its six readings when 20 ms have passed since the last (line 767).
void AmplifierCore::runLabFirmware(Micros now) {
    LabFirmware& fw = *lab_firmware_;
    fw.loop(static_cast<float>(static_cast<double>(now.count()) / 1e6));  // micros() / 1e6
    CoilCurrents_A setpoint_A{};
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const auto& coil = coils::serialtransfer::kFirmwareCoils[k];
        setpoint_A[coil.channel] =
            coil.sign * fw.coils()[k].signedFraction() * config_.full_scale_A[coil.channel];
    }
    peer_.setSetpoints_A(setpoint_A.data());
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
        peer_.latchFault(bit(coils::CoilFault::Overcurrent));
        log(now, AmplifierEventKind::Fault,
            "fault: overcurrent on coil " + std::to_string(overcurrent_channel_ + 1) +
                ": every coil zeroed, disarmed");
    }
    // The watchdog and the slew toward the setpoints: the firmware's own code. The peer arms
    // only on a v1 ARM, so under SerialTransfer its watchdog never fires (that firmware has none).
    releaseHeldArm(now);
    peer_.tick(now.count());
    if (lab_firmware_ && config_.coil_log_period)
        monitorCoilOutputs(now);  // after the slew: what the coils carry at `now`
    noteWaveformStopped();        // the watchdog, a latched fault

    double sum_sq = 0.0;
    for (std::size_t i = 0; i < kCoilCount; ++i)
        sum_sq += peer_.output_A(i) * peer_.output_A(i);
    const double target_C = config_.ambient_C + config_.heating_C_per_A2 * sum_sq;
    const double alpha = std::min(1.0, std::chrono::duration<double>(dt).count() / 5.0);
    temperature_C_ += (target_C - temperature_C_) * alpha;
}

}  // namespace microsteer::amplifier
