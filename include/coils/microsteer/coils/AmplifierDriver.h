#pragma once
// The CoilDriver for a real (or emulated) amplifier: speaks protocol v1 or the SerialTransfer
// profile over a ByteTransport from its own I/O thread. The transport is created inside that
// thread (from the factory) and never touched by any other thread; callers exchange small
// value types with it under one mutex, and safeStop() uses atomics only.
//
// Safety rules it enforces (docs/protocol.md, "Safety"):
//  - starts disarmed; apply() is refused unless armed; currents beyond the limits are refused;
//  - while armed something is sent at least every command_period (< the 200 ms watchdog), but
//    only while the loop is alive: a command not refreshed by apply() within command_lifetime
//    -> zeros + DISARM and a latched fault StaleCommand, so heartbeats cannot keep an old
//    field on after the loop stopped (a stalled camera, a hung loop thread);
//  - no reply for reply_timeout, a NACK of a command, an amplifier fault, or measured currents
//    that disagree with the command -> zeros + DISARM on the wire and a latched fault;
//  - transport failure -> Disconnected, armed false, fault LinkLost;
//  - re-arming is only ever an explicit requestArm(); the I/O thread does the ARM handshake,
//    so the caller never waits for it (armProgress() says how it stands);
//  - safeStop() (any thread, noexcept) and the destructor send zeros and DISARM; for the
//    SerialTransfer firmware, which has no watchdog, zeros are also repeated while disarmed.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "microsteer/coils/ByteTransport.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/CurrentLimits.h"
#include "microsteer/coils/ProtocolV1.h"
#include "microsteer/coils/SerialTransferProtocol.h"
#include "microsteer/coils/SerialTransferRollingField.h"

namespace microsteer::coils {

class IoWakeup;            // src/coils/IoWakeup.h
class AmplifierIoSession;  // src/coils/AmplifierIoSession.h: the I/O thread

// The I/O thread's state (docs/coils.md, "The I/O thread's states"). Connecting: the port opens
// and the handshake runs. Disarmed: zeros (repeated for firmware without a watchdog); an arm
// request goes out from here. Armed: commands, keep-alive and the checks. Fault: disarmed by a
// fault (zeros and DISARM went out), latched until an arm request. Stopped: the thread ended
// (the driver exits, the handshake failed or the transport is gone).
enum class AmplifierIoState { Connecting, Disarmed, Armed, Fault, Stopped };
const char* toString(AmplifierIoState state);

// V1: microsteer's own. SerialTransfer: the lab's main_new_arduino firmware (duty cycles,
// status streamed every 20 ms). SerialTransferMain2: its older main2 firmware (field-level
// slots, no replies: nothing is confirmed). docs/protocol.md.
enum class WireProtocol { V1, SerialTransfer, SerialTransferMain2 };
const char* toString(WireProtocol protocol);
bool isSerialTransfer(WireProtocol protocol);
// "v1", "serialtransfer" or "serialtransfer-main2".
Result<WireProtocol> parseWireProtocol(std::string_view text);

struct AmplifierDriverOptions {
    // Host-side limit per coil (the pipeline passes the configured coils.max_abs_A); the
    // effective limit is the smaller of this and the amplifier's HELLO, on the wire's grid.
    CoilCurrents_A max_current_A{CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A,
                                 CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A,
                                 CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A};
    std::chrono::milliseconds command_period{10};  // heartbeat/refresh while armed (< 20 ms)
    // How long a command stays valid without a new apply(). The loop refreshes its command on
    // every frame and every 50 ms while it waits for one (LoopCore::waitingForFrame), so only
    // a loop that stopped running lets it expire.
    std::chrono::milliseconds command_lifetime{500};
    std::chrono::milliseconds status_period{20};
    std::chrono::milliseconds reply_timeout{300};
    // main_new_arduino streams a status every 20 ms; none for this long is a fault that zeroes
    // (LinkLost), armed or not. Fifteen of its periods: a busy USB host or a slow loop of the
    // firmware (its rolling-field maths) does not trip it, a dead or unplugged board does.
    std::chrono::milliseconds status_timeout{300};
    // SerialTransfer profiles: per host channel (+x, -x, +y, -y, +z, -z), the current the coil
    // carries at duty 1, so duty = current / full scale. The effective limit never exceeds it
    // (the firmware clips a duty above 1 coil by coil, which would turn the field). 5 A: the
    // cap, the safe guess (a real full scale below it only makes the field weaker).
    CoilCurrents_A full_scale_A{CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A,
                                CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A,
                                CurrentLimits::kMaxAbsCap_A, CurrentLimits::kMaxAbsCap_A};
    std::chrono::milliseconds handshake_timeout{2000};
    // How long the amplifier may take to acknowledge ARM (resent every 150 ms meanwhile).
    // Nobody waits for it (the loop goes on with the field off), so it can be generous: an
    // amplifier that checks its bridges before it arms may take a second.
    std::chrono::milliseconds arm_timeout{3000};
    std::chrono::milliseconds write_timeout{100};
    // Open/shorted coil: |measured - commanded| > abs + rel*|commanded| on `consecutive`
    // statuses in a row, once the command has been steady for `settle` (slew, filtering).
    double mismatch_abs_A{0.25};
    double mismatch_rel{0.10};
    std::chrono::milliseconds mismatch_settle{150};
    int mismatch_consecutive{3};
    // The I/O thread puts stops on the wire; with real-time priority (SCHED_FIFO, above the
    // loop thread) a busy machine cannot delay that. 0: normal priority.
    int io_thread_priority{21};
};

class AmplifierDriver final : public CoilDriver {
  public:
    using TransportFactory = std::function<Result<std::unique_ptr<ByteTransport>>()>;

    AmplifierDriver(TransportFactory factory, WireProtocol protocol, serialtransfer::Layout layout,
                    AmplifierDriverOptions options, std::string description);
    ~AmplifierDriver() override;

    // Refused at once (armProgress() Failed) when not connected; otherwise the I/O thread
    // sends ARM and waits for its ACK. A safeStop() before the ACK cancels it.
    void requestArm() override;
    ArmProgress armProgress() const override;
    Result<void> apply(const CoilCurrents_A& currents_A) override;
    // Protocol v1 with an amplifier of version 1.1 or later (HELLO): SET_WAVEFORM, sent only
    // when the waveform differs from the one playing (a refresh only keeps it alive, as
    // apply() does; HEARTBEAT feeds the amplifier's watchdog meanwhile). The SerialTransfer
    // profiles: the firmware's own rolling-field slots (SerialTransferRollingField.h), sent
    // only when they change and repeated every command period like any command; a waveform
    // those slots cannot render exactly is refused with the reason (canRender() false).
    // Refused, with rendersWaveforms() false, for a 1.0 amplifier, once an amplifier answered
    // SET_WAVEFORM with NACK unknown type, and for a SerialTransfer layout without the rolling
    // slots (then the caller samples the field with apply()).
    Result<void> applyWaveform(const CoilWaveform_A& waveform) override;
    bool rendersWaveforms() const override;
    bool canRender(const CoilWaveform_A& waveform) const override;
    void safeStop() noexcept override;
    CoilStatus status() const override;
    void statusInto(CoilStatus& out) const override;
    std::string describe() const override;
    // The effective limits and the protocol's current encoding (int32 mA or float32 A).
    AcceptedCurrents acceptedCurrents() const override;

    // Blocks until the handshake (main_new_arduino: its first status; main2: the port opened)
    // succeeded or failed.
    Result<void> waitConnected(std::chrono::milliseconds timeout);
    // One STATUS round trip (request -> reply; main_new_arduino: its next streamed status;
    // main2: an error, it never replies), for tests, benchmarks and diagnostics.
    Result<CoilStatus> queryStatus(std::chrono::milliseconds timeout);
    // The effective per-coil limits: min(configured, the amplifier's HELLO), toward zero onto
    // the wire's grid. A HELLO that makes no sense (<= 0, absurd) refuses the connection.
    CoilCurrents_A limits_A() const;
    std::optional<v1::HelloInfo> firmware() const;
    // How the I/O thread is scheduled (real-time or not, and why); empty until it has started.
    std::string ioThreadScheduling() const;
    // The I/O thread's state, as of the end of its newest pass (diagnostics and tests).
    AmplifierIoState ioState() const { return io_state_.load(); }

  private:
    friend class AmplifierIoSession;  // the I/O thread: shares the state below with callers
    // Takes the HELLO's limits (the effective limit narrows to them); an error refuses it.
    Result<void> acceptHello(const v1::HelloInfo& hello, const std::string& device);
    // The error applyWaveform() answers with, or nothing when waveforms go out.
    std::optional<Error> waveformRefusal() const;
    // SerialTransfer: how the firmware's rolling slots would render `waveform` (limits_A_ held).
    serialtransfer::RollingFieldFit rollingFit(const CoilWaveform_A& waveform) const;
    // The amplifier answered SET_WAVEFORM with NACK unknown type: none from now on.
    void waveformUnknownToTheAmplifier();

    const AmplifierDriverOptions options_;
    const std::string description_;
    const WireProtocol protocol_;
    const serialtransfer::Layout layout_;
    const bool layout_has_rolling_slots_;
    TransportFactory factory_;

    mutable std::mutex mutex_;
    std::condition_variable result_cv_;
    // Shared with the I/O thread (under mutex_).
    CoilStatus status_{};
    CoilCurrents_A limits_A_{};
    std::optional<v1::HelloInfo> hello_;
    std::string io_thread_scheduling_;
    enum class Connection { Connecting, Connected, Failed } connection_{Connection::Connecting};
    Error connection_error_{};
    CoilCurrents_A pending_currents_{};
    bool currents_pending_{false};
    CoilWaveform_A pending_waveform_{};
    bool waveform_pending_{false};  // the newest of apply() and applyWaveform() wins
    // Whether the amplifier renders SET_WAVEFORM: unknown until HELLO, then its version
    // (>= 1.1) says, until a NACK unknown type says otherwise.
    enum class WaveformSupport { Unknown, Yes, No } waveform_support_{WaveformSupport::Unknown};
    std::string waveform_refusal_;
    std::uint64_t arm_requested_{0};
    std::uint64_t arm_done_{0};
    Result<void> arm_result_{};
    // stop_generation_ when the newest request was made: a stop since cancels it, also before
    // the I/O thread has picked it up.
    std::uint64_t arm_stop_generation_{0};
    std::optional<Error> arm_refused_;  // the newest request, refused before it went out
    std::uint64_t query_requested_{0};
    std::uint64_t query_done_{0};
    Result<void> query_result_{};

    // Wakes the I/O thread out of its wait for bytes (safeStop, apply, arm, queries).
    std::unique_ptr<IoWakeup> wakeup_;
    // Lock-free so that safeStop() can be called from anywhere.
    std::atomic<bool> armed_{false};
    std::atomic<std::uint64_t> stop_generation_{0};
    std::atomic<bool> exit_{false};
    std::atomic<AmplifierIoState> io_state_{AmplifierIoState::Connecting};

    std::thread thread_;  // last: started after everything above exists
};

}  // namespace microsteer::coils
