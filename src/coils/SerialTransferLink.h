#pragma once
// LinkProtocol for the lab's SerialTransfer firmware: no handshake, no arm, no watchdog;
// DISARM is a command of zeros. Two profiles (docs/protocol.md, "SerialTransfer profiles"):
//  - main_new_arduino: 17 floats, the coil slots are duty cycles in the firmware's coil order
//    and sign; it streams six measured currents every 20 ms, which are STATUS, never the
//    answer to a command;
//  - main2: 10 floats, field-level slots only (pair duties), and it never replies.
// A rotating field goes out in the firmware's own rolling slots (SerialTransferRollingField.h)
// when it fits them; the command then repeated (keepAlive) is that one, until a current
// command or a stop (zeros in every slot) replaces it.

#include "LinkProtocol.h"
#include "microsteer/coils/SerialTransferProtocol.h"
#include "microsteer/coils/SerialTransferRollingField.h"

namespace microsteer::coils {

enum class SerialTransferFirmware { MainNewArduino, Main2 };

serialtransfer::RollingFirmware rollingFirmwareOf(SerialTransferFirmware firmware);
// Whether `layout` has every slot a rotating field needs (a custom layout may not).
bool layoutHasRollingSlots(const serialtransfer::Layout& layout, SerialTransferFirmware firmware);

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
    // Heartbeat: the last command again, the rolling slots while they play.
    LinkRequest keepAlive() const override { return LinkRequest::Heartbeat; }
    // The waveform the next SetWaveform carries; it must fit (rollingFit(w) accepted it).
    void stageWaveform(const CoilWaveform_A& waveform) override;

    void decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) override;
    std::uint64_t errors() const override { return decoder_.stats().errors() + bad_payloads_; }
    std::string name() const override;
    // The full scale per channel must make sense (serialtransfer::validateFullScale).
    std::optional<Error> configurationError(const std::string& device) const override;
    std::string connectedMessage(const std::string& device) const override;
    std::string armedMessage() const override;
    bool waveformPhaseFromMeasurement() const override { return true; }  // its own micros()
    std::string mismatchCauses() const override {
        return ", or coils.full_scale_A not the board's";
    }

  private:
    SerialTransferFirmware firmware_;
    serialtransfer::Layout layout_;
    CoilCurrents_A full_scale_A_;
    serialtransfer::Decoder decoder_;
    std::vector<serialtransfer::Packet> packets_;
    serialtransfer::RollingFieldSlots staged_{};
    bool rolling_{false};  // the last command sent was the rolling slots
    std::uint64_t bad_payloads_{0};
};

}  // namespace microsteer::coils
