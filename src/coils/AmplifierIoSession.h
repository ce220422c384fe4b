#pragma once
// The amplifier driver's I/O thread as an explicit state machine (docs/coils.md, "The I/O
// thread's states"): Connecting (open the port, the handshake), Disarmed (zeros; an arm request
// goes out from here), Armed (commands, keep-alive, the coil checks), Fault (disarmed by a
// fault, zeros on the wire; latched until an arm request), Stopped (the thread ends). Each
// state's function serves one pass of the link and returns the next state. Everything only the
// I/O thread touches lives here; what it shares with the callers stays in the AmplifierDriver
// (under its mutex, or atomic). The protocol differences are the LinkProtocol's.
// Private to the coils library.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "LinkProtocol.h"
#include "RenderedWaveform.h"
#include "microsteer/coils/AmplifierDriver.h"
#include "microsteer/core/Clock.h"

namespace microsteer::coils {

class AmplifierIoSession {
  public:
    explicit AmplifierIoSession(AmplifierDriver& driver);
    // From Connecting to Stopped: returns when the driver exits, the handshake failed or the
    // transport is gone.
    void run();

  private:
    // What the callers queued since the previous pass (taken under the driver's mutex).
    struct Requests {
        std::uint64_t arm_ticket{0};
        bool arm_cancelled{false};  // a stop came after the request: it never goes out
        std::uint64_t query_ticket{0};
        std::optional<CoilCurrents_A> currents;
        std::optional<CoilWaveform_A> waveform;
    };

    // The states (one pass each; the return value is the next state).
    AmplifierIoState connect();
    AmplifierIoState serviceDisarmed();  // Disarmed and Fault
    AmplifierIoState serviceArmed();

    // Connecting.
    AmplifierIoState connectUnanswered();  // a firmware that never replies (main2)
    AmplifierIoState handshake();
    // One handshake event: whether the handshake is done; an error refuses the connection.
    Result<bool> handshakeEvent(const LinkEvent& e);

    // The parts of a pass, in their order on the wire.
    // Stops first, so nothing queued before a stop can follow it onto the wire; false once the
    // driver exits.
    bool serviceStop();
    Requests takeRequests();
    void serviceArmRequest(const Requests& requests, SteadyTime now);
    void serviceArmReply(SteadyTime now);  // ARM's timeout and resend
    void serviceCommands(const Requests& requests, SteadyTime now);
    void sendCurrents(const CoilCurrents_A& currents, SteadyTime now);
    void sendWaveform(const CoilWaveform_A& waveform, SteadyTime now);
    void pollStatus(std::uint64_t query_ticket, SteadyTime now);
    void serviceReplies();
    void onAck(const LinkEvent& e, SteadyTime now);
    void onNack(const LinkEvent& e);
    void onStatus(const LinkEvent& e, SteadyTime now);
    void checkCoils(const LinkEvent& e, SteadyTime now);  // the open/shorted-coil check
    void checkSilence(SteadyTime now);
    AmplifierIoState endOfPass() const;

    // Transitions.
    void enterArmed(std::uint16_t at_sequence, SteadyTime now, const std::string& message);
    // Zeros and DISARM on the wire; Fault when `fault` has bits (they latch until an arm
    // request), else Disarmed (Fault stays Fault).
    void wireSafeStop(std::uint32_t fault, const std::string& why);
    void onDisconnected(const Error& e);

    // The wire and the callers.
    std::uint16_t send(LinkRequest request, const CoilCurrents_A& currents);
    void pump(std::chrono::milliseconds slice);
    RenderedWaveform::Expectation expectation(std::uint16_t status_sequence,
                                              const CoilCurrents_A& measured_A, SteadyTime now);
    void finishConnection(std::optional<Error> error);
    void finishArm(Result<void> result);
    void finishQuery(Result<void> result);
    void publishErrors();
    bool armed() const { return state_ == AmplifierIoState::Armed; }

    AmplifierDriver& driver_;
    const AmplifierDriverOptions& options_;
    AmplifierIoState state_{AmplifierIoState::Connecting};

    std::unique_ptr<ByteTransport> transport_;
    std::unique_ptr<LinkProtocol> link_;
    ReplyModel replies_{ReplyModel::PerRequest};
    std::vector<std::uint8_t> out_;
    std::vector<LinkEvent> events_;
    std::array<std::uint8_t, 512> buffer_{};
    bool disconnected_{false};
    std::uint64_t transport_errors_{0};

    CoilCurrents_A commanded_{};
    SteadyTime last_command_{};
    SteadyTime last_fresh_command_{};  // the newest apply() (or the arm request)
    SteadyTime last_status_request_{};
    SteadyTime last_status_{};  // the newest STATUS (ReplyModel::StatusStream's silence)
    std::optional<SteadyTime> first_unanswered_;  // oldest request sent since the last reply
    std::uint64_t seen_stop_{0};

    std::uint64_t handled_arm_{0};
    std::optional<std::uint16_t> arm_sequence_;  // an ARM awaiting its ACK
    std::uint16_t armed_at_sequence_{0};
    SteadyTime arm_deadline_{};
    SteadyTime arm_last_sent_{};

    std::uint64_t handled_query_{0};
    std::optional<std::uint16_t> query_sequence_;
    bool query_any_status_{false};  // SerialTransfer: the next measured reply answers it

    RenderedWaveform rendered_;  // what the amplifier plays (SET_WAVEFORM), as far as we know
    std::optional<std::uint16_t> waveform_sequence_;  // the newest SET_WAVEFORM sent
    std::uint16_t status_sequence_{0};                // the newest STATUS_REQUEST sent
    CoilCurrents_A settle_reference_{};
    SteadyTime settle_since_{};
    int mismatches_{0};
};

}  // namespace microsteer::coils
