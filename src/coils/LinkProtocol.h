#pragma once
// What the amplifier driver needs from a wire protocol, so one I/O loop serves both protocol
// v1 and the SerialTransfer profile. Private to the coils library.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/ProtocolV1.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/Result.h"

namespace microsteer::coils {

// SetWaveform encodes the waveform last given to stageWaveform() (v1 only; no bytes elsewhere).
enum class LinkRequest { Hello, Arm, Disarm, SetCurrents, Heartbeat, StatusRequest, SetWaveform };

// How the amplifier tells the host what it does, which decides what "silent" means.
enum class ReplyModel {
    PerRequest,    // v1: every request is answered; an unanswered one for too long is a fault
    StatusStream,  // main_new_arduino: a status every 20 ms on its own; a gap is a fault
    None,          // main2: never a byte back, so nothing the coils do is confirmed
};

struct LinkEvent {
    enum class Kind { HelloReply, Ack, Nack, Status };
    Kind kind{Kind::Status};
    std::uint16_t sequence{0};  // the request this answers (v1); 0 for SerialTransfer
    v1::MessageType about{v1::MessageType::Hello};
    v1::NackReason reason{v1::NackReason::UnknownType};
    std::optional<v1::HelloInfo> hello;
    CoilCurrents_A measured_A{};
    double temperature_C{0.0};
    std::uint32_t fault_flags{0};
    std::optional<bool> armed;  // unknown for SerialTransfer
};

class LinkProtocol {
  public:
    virtual ~LinkProtocol() = default;
    virtual bool hasHandshake() const = 0;  // HELLO / HELLO_REPLY
    virtual bool hasArm() const = 0;        // ARM / DISARM on the wire
    virtual bool hasWatchdog() const = 0;   // the amplifier zeroes by itself when we go silent
    // Appends the request's bytes (nothing when the protocol has no such message); returns the
    // sequence number used.
    virtual std::uint16_t encode(LinkRequest request, const CoilCurrents_A& currents_A,
                                 std::vector<std::uint8_t>& out) = 0;
    // What the next LinkRequest::SetWaveform carries (terms toward zero onto the wire's mA).
    virtual void stageWaveform(const CoilWaveform_A&) {}
    // Whether `request` is answered by exactly one reply (ReplyModel::PerRequest only).
    virtual bool expectsReply(LinkRequest request) const = 0;
    virtual ReplyModel replyModel() const = 0;
    // What keeps the armed amplifier fed between new commands: v1's HEARTBEAT, or the
    // command itself again for firmware without a heartbeat.
    virtual LinkRequest keepAlive() const = 0;
    virtual void decode(std::span<const std::uint8_t> bytes, std::vector<LinkEvent>& out) = 0;
    virtual std::uint64_t errors() const = 0;
    virtual std::string name() const = 0;

    // What is wrong with the link's configuration before a byte goes out (nothing by default).
    virtual std::optional<Error> configurationError(const std::string&) const {
        return std::nullopt;
    }
    // The status message once connected, for a protocol without a handshake (HELLO says it
    // otherwise); `device`: the transport.
    virtual std::string connectedMessage(const std::string& device) const {
        return "connected to " + device;
    }
    // The status message once armed.
    virtual std::string armedMessage() const { return "armed"; }
    // Whether the firmware renders a waveform from its own clock, so the host takes its phase
    // from what it measures rather than from the send and ACK times.
    virtual bool waveformPhaseFromMeasurement() const { return false; }
    // What else a measured current off its command may mean, appended to the fault message
    // (", or ..."; empty when nothing else).
    virtual std::string mismatchCauses() const { return {}; }
};

}  // namespace microsteer::coils
