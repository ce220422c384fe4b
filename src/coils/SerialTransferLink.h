#pragma once
// LinkProtocol for the SerialTransfer firmware: no handshake, no arm, no watchdog. Every
// command packet is answered by six measured currents; DISARM is a command of zeros.

#include "LinkProtocol.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace microsteer::coils {

class SerialTransferLink final : public LinkProtocol {
  public:
    explicit SerialTransferLink(serialtransfer::Layout layout) : layout_(std::move(layout)) {}
    bool hasHandshake() const override { return false; }
    bool hasArm() const override { return false; }
    bool hasWatchdog() const override { return false; }
    std::uint16_t encode(LinkRequest request, const CoilCurrents_A& currents_A,
                         std::vector<std::uint8_t>& out) override;
    bool expectsReply(LinkRequest request) const override;
    void decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) override;
    std::uint64_t errors() const override { return decoder_.stats().errors() + bad_payloads_; }
    std::string name() const override { return "SerialTransfer (" + layout_.describe() + ")"; }

  private:
    serialtransfer::Layout layout_;
    serialtransfer::Decoder decoder_;
    std::vector<serialtransfer::Packet> packets_;
    std::uint64_t bad_payloads_{0};
};

}  // namespace microsteer::coils
