#include "SerialTransferLink.h"

#include <algorithm>
#include <limits>

namespace microsteer::coils {

namespace {
constexpr std::uint8_t kCommandPacketId = 0;  // the firmware reads any id (it never checks)
}

ReplyModel SerialTransferLink::replyModel() const {
    return firmware_ == SerialTransferFirmware::MainNewArduino ? ReplyModel::StatusStream
                                                               : ReplyModel::None;
}

std::string SerialTransferLink::name() const {
    return firmware_ == SerialTransferFirmware::MainNewArduino
               ? "SerialTransfer, main_new_arduino (" + layout_.describe() + ")"
               : "SerialTransfer, main2 (" + layout_.describe() + ")";
}

std::optional<Error> SerialTransferLink::configurationError(const std::string& device) const {
    if (Result<void> fs = serialtransfer::validateFullScale(full_scale_A_, device); !fs)
        return fs.error();
    return std::nullopt;
}

std::string SerialTransferLink::connectedMessage(const std::string& device) const {
    if (firmware_ == SerialTransferFirmware::Main2) {
        return "connected to the main2 firmware on " + device +
               ": it never replies, so nothing the coils do is confirmed (no measured currents, "
               "no fault detection, no watchdog)";
    }
    return "connected to the main_new_arduino firmware on " + device +
           " (its status stream runs; it has no watchdog: zeros are sent on every stop)";
}

std::string SerialTransferLink::armedMessage() const {
    return firmware_ == SerialTransferFirmware::Main2
               ? "armed, unconfirmed (main2 never replies; the host is the only watchdog)"
               : "armed (SerialTransfer: the host is the only watchdog)";
}

serialtransfer::RollingFirmware rollingFirmwareOf(SerialTransferFirmware firmware) {
    return firmware == SerialTransferFirmware::MainNewArduino
               ? serialtransfer::RollingFirmware::MainNewArduino
               : serialtransfer::RollingFirmware::Main2;
}

bool layoutHasRollingSlots(const serialtransfer::Layout& layout, SerialTransferFirmware firmware) {
    using serialtransfer::Field;
    const auto has = [&](Field f) {
        return std::find(layout.fields.begin(), layout.fields.end(), f) != layout.fields.end();
    };
    const bool amplitude = firmware == SerialTransferFirmware::Main2 || has(Field::Amplitude);
    return amplitude && has(Field::Alpha) && has(Field::Gamma) && has(Field::Frequency) &&
           has(Field::Psi) && has(Field::Bx) && has(Field::By) && has(Field::Bz);
}

void SerialTransferLink::stageWaveform(const CoilWaveform_A& waveform) {
    // The driver fitted it against its limits before queuing it; the limits do not matter to
    // the slots themselves, so infinite ones here only recompute the same slots.
    CoilCurrents_A no_limit{};
    no_limit.fill(std::numeric_limits<double>::infinity());
    staged_ = serialtransfer::fitRollingField(waveform, full_scale_A_, no_limit,
                                              rollingFirmwareOf(firmware_))
                  .slots;
}

std::uint16_t SerialTransferLink::encode(LinkRequest request, const CoilCurrents_A& currents_A,
                                         std::vector<std::uint8_t>& out) {
    CoilCurrents_A sent = currents_A;
    switch (request) {
        case LinkRequest::Hello:
        case LinkRequest::Arm:
            return 0;  // the firmware has none of these
        case LinkRequest::SetWaveform:
            rolling_ = true;
            break;
        case LinkRequest::Disarm:
            rolling_ = false;  // zeros in every slot: field, rolling and coil slots alike
            sent = CoilCurrents_A{};
            break;
        case LinkRequest::SetCurrents:
            rolling_ = false;
            break;
        case LinkRequest::Heartbeat:
        case LinkRequest::StatusRequest:
            break;  // the command again: the firmware keeps the last one anyway
    }
    if (rolling_) {
        serialtransfer::appendPacket(out, kCommandPacketId,
                                     serialtransfer::encodeCommandPayload(
                                         layout_, serialtransfer::valuesForRollingField(staged_)));
        return 0;
    }
    const serialtransfer::FieldValues values =
        firmware_ == SerialTransferFirmware::MainNewArduino
            ? serialtransfer::dutiesForCurrents(sent, full_scale_A_)
            : serialtransfer::pairDutiesForCurrents(sent, full_scale_A_);
    serialtransfer::appendPacket(out, kCommandPacketId,
                                 serialtransfer::encodeCommandPayload(layout_, values));
    return 0;
}

void SerialTransferLink::decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) {
    packets_.clear();
    decoder_.feed(bytes, packets_);
    for (const serialtransfer::Packet& p : packets_) {
        const auto measured = serialtransfer::decodeMeasured(p.payload);
        if (!measured || firmware_ == SerialTransferFirmware::Main2) {
            ++bad_payloads_;  // main2 sends nothing: whatever arrives is not its
            continue;
        }
        LinkEvent e;
        e.kind = LinkEvent::Kind::Status;
        e.measured_A = serialtransfer::hostChannelsFromFirmwareOrder(*measured);
        out.push_back(e);
    }
}

}  // namespace microsteer::coils
