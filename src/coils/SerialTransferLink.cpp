#include "SerialTransferLink.h"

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

std::uint16_t SerialTransferLink::encode(LinkRequest request, const CoilCurrents_A& currents_A,
                                         std::vector<std::uint8_t>& out) {
    CoilCurrents_A sent = currents_A;
    switch (request) {
        case LinkRequest::Hello:
        case LinkRequest::Arm:
        case LinkRequest::SetWaveform:
            return 0;  // the firmware has none of these (its own rolling slots are not used)
        case LinkRequest::Disarm:
            sent = CoilCurrents_A{};
            break;
        case LinkRequest::SetCurrents:
        case LinkRequest::Heartbeat:
        case LinkRequest::StatusRequest:
            break;  // the command again: the firmware keeps the last one anyway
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
