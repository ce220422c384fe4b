#pragma once
// LinkProtocol for microsteer protocol v1.

#include "LinkProtocol.h"

namespace microsteer::coils {

class V1Link final : public LinkProtocol {
  public:
    bool hasHandshake() const override { return true; }
    bool hasArm() const override { return true; }
    bool hasWatchdog() const override { return true; }
    std::uint16_t encode(LinkRequest request, const CoilCurrents_A& currents_A,
                         std::vector<std::uint8_t>& out) override;
    void stageWaveform(const CoilWaveform_A& waveform) override { staged_waveform_ = waveform; }
    bool expectsReply(LinkRequest) const override { return true; }
    ReplyModel replyModel() const override { return ReplyModel::PerRequest; }
    LinkRequest keepAlive() const override { return LinkRequest::Heartbeat; }
    void decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) override;
    std::uint64_t errors() const override { return decoder_.stats().errors() + bad_payloads_; }
    std::string name() const override { return "protocol v1"; }

  private:
    v1::Decoder decoder_;
    std::vector<v1::Frame> frames_;
    std::uint16_t next_sequence_{1};
    std::uint64_t bad_payloads_{0};
    CoilWaveform_A staged_waveform_{};
};

}  // namespace microsteer::coils
