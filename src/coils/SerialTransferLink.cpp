#include "SerialTransferLink.h"

namespace microsteer::coils {

namespace {
constexpr std::uint8_t kCommandPacketId = 0;
}

bool SerialTransferLink::expectsReply(LinkRequest request) const {
    return request == LinkRequest::SetCurrents || request == LinkRequest::Disarm ||
           request == LinkRequest::StatusRequest || request == LinkRequest::Heartbeat;
}

std::uint16_t SerialTransferLink::encode(LinkRequest request, const CoilCurrents_A& currents_A,
                                         std::vector<std::uint8_t>& out) {
    CoilCurrents_A sent = currents_A;
    switch (request) {
        case LinkRequest::Hello:
        case LinkRequest::Arm:
            return 0;  // the firmware has neither
        case LinkRequest::Disarm:
            sent = CoilCurrents_A{};
            break;
        case LinkRequest::SetCurrents:
        case LinkRequest::Heartbeat:
        case LinkRequest::StatusRequest:
            break;  // re-sending the command is its status poll
    }
    serialtransfer::appendPacket(
        out, kCommandPacketId,
        serialtransfer::encodeCommandPayload(layout_, serialtransfer::valuesForCurrents(sent)));
    return 0;
}

void SerialTransferLink::decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) {
    packets_.clear();
    decoder_.feed(bytes, packets_);
    for (const serialtransfer::Packet& p : packets_) {
        const auto measured = serialtransfer::decodeMeasured(p.payload);
        if (!measured) {
            ++bad_payloads_;
            continue;
        }
        LinkEvent e;
        e.kind = LinkEvent::Kind::Status;
        e.measured_A = *measured;
        out.push_back(e);
    }
}

}  // namespace microsteer::coils
