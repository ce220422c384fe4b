#pragma once
// LinkProtocol for the lab's SerialTransfer firmware: no handshake, no arm, no watchdog;
// DISARM is a command of zeros. Two profiles (docs/protocol.md, "SerialTransfer profiles"):
//  - main_new_arduino: 17 floats, the coil slots are duty cycles in the firmware's coil order
//    and sign; it streams six measured currents every 20 ms, which are STATUS, never the
//    answer to a command;
//  - main2: 10 floats, field-level slots only (pair duties), and it never replies.

#include "LinkProtocol.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace microsteer::coils {

enum class SerialTransferFirmware { MainNewArduino, Main2 };

class SerialTransferLink final : public LinkProtocol {
  public:
    // `full_scale_A`: per host channel, the current at duty 1 (validated by the caller).
    SerialTransferLink(SerialTransferFirmware firmware, serialtransfer::Layout layout,
                       const CoilCurrents_A& full_scale_A)
        : firmware_(firmware), layout_(std::move(layout)), full_scale_A_(full_scale_A) {}
    bool hasHandshake() const override { return false; }
    bool hasArm() const override { return false; }
    bool hasWatchdog() const override { return false; }
    std::uint16_t encode(LinkRequest request, const CoilCurrents_A& currents_A,
                         std::vector<std::uint8_t>& out) override;
    bool expectsReply(LinkRequest) const override { return false; }
    ReplyModel replyModel() const override;
    LinkRequest keepAlive() const override { return LinkRequest::SetCurrents; }
    void decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) override;
    std::uint64_t errors() const override { return decoder_.stats().errors() + bad_payloads_; }
    std::string name() const override;

  private:
    SerialTransferFirmware firmware_;
    serialtransfer::Layout layout_;
    CoilCurrents_A full_scale_A_;
    serialtransfer::Decoder decoder_;
    std::vector<serialtransfer::Packet> packets_;
    std::uint64_t bad_payloads_{0};
};

}  // namespace microsteer::coils
