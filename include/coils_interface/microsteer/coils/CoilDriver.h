#pragma once
// What the loop talks to: something that turns six currents into six coil currents.
// Implementations: simulated coils (the simulated world) and the amplifier driver (a wire
// protocol over a ByteTransport).
//
// Safety contract: every implementation starts disarmed with zero current, refuses apply()
// while disarmed, and calls safeStop() from its destructor.
//
// Arming is asynchronous: requestArm() returns at once and armProgress() says, without
// waiting, whether the device has confirmed it; the loop thread never waits for a device.

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>

#include "microsteer/coils/ArmProgress.h"
#include "microsteer/core/CoilWaveform.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/CurrentEncoding.h"
#include "microsteer/core/Result.h"

namespace microsteer::coils {

enum class CoilFault : std::uint32_t {
    None = 0,
    Overcurrent = 1u << 0,
    Overtemperature = 1u << 1,
    WatchdogExpired = 1u << 2,
    OpenOrShortedCoil = 1u << 3,  // measured current disagrees with the command
    LinkLost = 1u << 4,
    ProtocolError = 1u << 5,
    // Host side: the loop stopped refreshing its command (a stalled loop or a dead loop
    // thread), so the driver zeroed the coils rather than keep an old field on.
    StaleCommand = 1u << 6,
};

struct CoilStatus {
    bool connected{false};
    bool armed{false};
    CoilCurrents_A commanded_A{};
    CoilCurrents_A measured_A{};  // as reported by the amplifier (or the simulation)
    double temperature_C{0.0};
    std::uint32_t fault_flags{0};     // CoilFault bits
    std::uint64_t errors_counted{0};  // rejected or corrupt frames so far
    std::string message;              // the latest fault or state change, for people
};

// What a driver's device accepts, for the loop's limiter: the effective limit is the smaller
// of the configured one and `max_abs_A`, and the limiter quantises toward zero onto
// `encoding`'s grid, so what it commands is exactly what the wire carries (docs/coils.md).
struct AcceptedCurrents {
    static constexpr double kNoLimit = std::numeric_limits<double>::infinity();
    // The device's own maximum per coil (an amplifier's HELLO, narrowed by the host's limit);
    // kNoLimit for a device without one (the simulated coils).
    CoilCurrents_A max_abs_A{kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit, kNoLimit};
    CurrentEncoding encoding{CurrentEncoding::Exact};
};

class CoilDriver {
  public:
    virtual ~CoilDriver() = default;
    CoilDriver(const CoilDriver&) = delete;
    CoilDriver& operator=(const CoilDriver&) = delete;

    // Arming is always an explicit action; after a fault it is the only way back.
    // Asks for it and returns at once (never waits for the device); a device that arms at once
    // is armed on return. A request replaces an earlier one still pending. safeStop() cancels a
    // pending request: a confirmation that arrives after the stop does not arm.
    virtual void requestArm() = 0;
    // The newest request's progress; never blocks (a lock held for a copy at most). Armed only
    // while nothing has stopped the coils since the confirmation.
    virtual ArmProgress armProgress() const = 0;
    // requestArm(), then waits for the answer: for callers that may wait (tests, tools), never
    // the loop thread. A device that has not answered within `timeout` is stopped (safeStop).
    Result<void> arm(std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
    // Sends six currents. Refused (InvalidArgument) while disarmed; the values must already be
    // within limits (the coil layer's limiter guarantees it; drivers check again).
    virtual Result<void> apply(const CoilCurrents_A& currents_A) = 0;
    // Hands the device a rotating field to render itself, phase-continuously; same rules as
    // apply() (refused while disarmed; every coil's peak within its limit), and like a command
    // it lives only while refreshed: call it again (the same waveform is not re-sent) as often
    // as apply(). apply() ends it. Refused by a device that renders none (the default; the lab's
    // firmware; an old amplifier, known from its HELLO or from its refusal): then
    // rendersWaveforms() is false, and the caller samples the field itself, one apply() a frame.
    virtual Result<void> applyWaveform(const CoilWaveform_A& waveform);
    // Whether applyWaveform() can be used; false for good once the device said it cannot
    // (an applyWaveform() refused while this is false means "sample instead", not a fault).
    virtual bool rendersWaveforms() const { return false; }
    // Whether this particular waveform can be rendered: a device may render only some shapes
    // (the lab firmware's rolling-field equations: a circle of one amplitude on all axes, a
    // bias only along its axis). False: the caller samples this one and may ask again for the
    // next. Cheap and allocation-free (the loop asks every frame). Default: rendersWaveforms().
    virtual bool canRender(const CoilWaveform_A&) const { return rendersWaveforms(); }
    // Zero every coil and disarm. Callable from any thread and any failure path; never throws.
    virtual void safeStop() noexcept = 0;
    // Latest known state (non-blocking).
    virtual CoilStatus status() const = 0;
    // The same into `out`, reusing its message's capacity: the loop reads the status every
    // frame and must not allocate (a driver whose message outgrows the short-string buffer
    // would otherwise cost an allocation a frame). The default copies status().
    virtual void statusInto(CoilStatus& out) const { out = status(); }
    virtual std::string describe() const = 0;
    // Known once the driver is connected (openAmplifier returns connected drivers). The
    // default suits a device with no wire and no limit of its own; a driver that has either
    // overrides it, and a driver that wraps another forwards it.
    virtual AcceptedCurrents acceptedCurrents() const { return {}; }

  protected:
    CoilDriver() = default;
};

inline Result<void> CoilDriver::arm(std::chrono::milliseconds timeout) {
    requestArm();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (ArmProgress p = armProgress();; p = armProgress()) {
        if (p.state == ArmState::Armed)
            return {};
        if (p.state == ArmState::Failed)
            return p.failure;
        if (p.state == ArmState::None || std::chrono::steady_clock::now() >= deadline) {
            safeStop();
            return makeError(ErrorCategory::Timeout,
                             p.state == ArmState::None
                                 ? "arming cancelled: the coils were stopped meanwhile"
                                 : "the coils did not answer the arm request within " +
                                       std::to_string(timeout.count()) + " ms");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

inline Result<void> CoilDriver::applyWaveform(const CoilWaveform_A&) {
    return makeError(ErrorCategory::InvalidArgument,
                     "these coils render no waveform themselves: the loop samples the field");
}

}  // namespace microsteer::coils
