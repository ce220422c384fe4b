#pragma once
// Protocol v1's amplifier side as the firmware runs it: HELLO -> HELLO_REPLY; ARM clears
// latched faults and arms; SET_CURRENTS (armed, every coil within its limit) sets the
// setpoints, which the outputs follow at the slew limit; DISARM zeroes every coil at once;
// HEARTBEAT is acknowledged; STATUS_REQUEST -> STATUS; SET_WAVEFORM (armed, its peak on every
// coil within the limit, its frequency within `waveform_max_frequency_mHz`) plays a rotating
// field rendered at every tick (RotatingWaveform.h), phase-continuous from one waveform to the
// next, until SET_CURRENTS, DISARM, a fault or the watchdog ends it; any other type -> NACK.
// Every valid frame feeds the watchdog: armed and no valid frame for `watchdog_us` -> every
// coil zeroed, the waveform stopped, disarmed, WatchdogExpired latched. Portable C++14 (see
// V1FrameParser.h): the host's AmplifierCore (the emulator) and firmware/microsteer_mega run this
// same code.

#include <stddef.h>
#include <stdint.h>

#include "microsteer/amplifier/portable/RotatingWaveform.h"
#include "microsteer/amplifier/portable/V1FrameParser.h"

namespace microsteer {
namespace amplifier {
namespace portable {

// coils::CoilFault's bits that the amplifier itself latches.
constexpr uint32_t kFaultOvercurrent = 1u << 0;
constexpr uint32_t kFaultWatchdogExpired = 1u << 2;

enum class PeerEvent : uint8_t {
    Connected,       // HELLO
    Armed,           // value: the latched fault flags the ARM cleared
    Disarmed,        // DISARM while armed
    WatchdogZeroed,  // value: microseconds since the last valid frame
    Energised,       // some coil's output left zero
    Zeroed,          // every output back at zero
};

// What the peer needs from its surroundings: a byte sink for replies, the measured currents
// for STATUS, a log. The emulator implements it over a pty, the firmware over the board.
class V1PeerIo {
  public:
    virtual void write(const uint8_t* bytes, size_t count) = 0;
    virtual void measure(int32_t measured_mA[kCoils], int16_t& temperature_cC) = 0;
    virtual void onEvent(PeerEvent event, int64_t at_us, int64_t value) = 0;

  protected:
    ~V1PeerIo() = default;
};

struct V1PeerConfig {
    char firmware_name[17];  // NUL-terminated, at most 16 characters on the wire
    uint8_t version_major;
    uint8_t version_minor;
    uint8_t version_patch;
    // A SET_CURRENTS with any |coil| above its limit is refused whole (NACK over limit).
    int32_t limit_mA[kCoils];
    // What HELLO reports as each coil's maximum (normally the limit).
    int32_t hello_max_current_mA[kCoils];
    int64_t watchdog_us;
    double slew_A_per_s;
    // A SET_WAVEFORM faster than this (either sense) is refused (NACK over limit): the peer
    // renders at its tick rate and needs several ticks a turn. 100 Hz: ten updates a turn at
    // a 1 ms tick (the emulator's and microsteer_mega's).
    int32_t waveform_max_frequency_mHz = 100000;
    // False: a protocol 1.0 amplifier, which knows no SET_WAVEFORM (NACK unknown type, and it
    // keeps what it was doing); the emulator's --amplifier-version 1.0 tests a host against it.
    bool understands_waveform = true;
};

class V1Peer : private V1FrameSink {
  public:
    V1Peer(const V1PeerConfig& config, V1PeerIo& io);

    // Bytes from the host at the amplifier's time `now_us`.
    void receive(const uint8_t* bytes, size_t count, int64_t now_us);
    // One frame already parsed (the emulator's drop-every fault sits between parser and peer).
    void handle(const V1Frame& frame, int64_t now_us);
    // Watchdog, then the waveform's next sample (while one plays) as the setpoints, then the
    // outputs' slew toward the setpoints. Call often (the firmware: every pass of its main
    // loop, about 1 ms; the emulator: every millisecond): that is the waveform's update rate.
    void tick(int64_t now_us);
    // A fault found outside the protocol (an overcurrent): zero, disarm, latch `flags`.
    void latchFault(uint32_t flags);
    // Setpoints from another protocol's command (the emulator's SerialTransfer profile),
    // already checked against the limits by the caller. Stops a waveform.
    void setSetpoints_A(const double setpoint_A[kCoils]);

    bool armed() const { return armed_; }
    uint32_t faultFlags() const { return faults_; }
    double output_A(size_t coil) const { return output_A_[coil]; }
    double setpoint_A(size_t coil) const { return setpoint_A_[coil]; }
    bool waveformPlaying() const { return waveform_.playing(); }
    uint16_t lastAppliedSequence() const { return last_applied_sequence_; }
    const WaveformGenerator& waveform() const { return waveform_; }
    const V1ParserStats& parserStats() const { return parser_.stats(); }

  private:
    void onFrame(const V1Frame& frame) override;
    void reply(uint16_t sequence, uint8_t type, const uint8_t* payload, uint8_t length);
    void ack(const V1Frame& f);
    void nack(const V1Frame& f, uint8_t reason);
    void hello(const V1Frame& f);
    void status(const V1Frame& f);
    void setCurrents(const V1Frame& f);
    void setWaveform(const V1Frame& f);
    void zeroAll();

    V1PeerConfig config_;
    double limit_A_[kCoils];  // config_.limit_mA in amperes, for clamping a waveform
    V1PeerIo& io_;
    V1FrameParser parser_;
    int64_t receive_now_us_ = 0;
    bool armed_ = false;
    bool energised_ = false;
    uint32_t faults_ = 0;
    uint16_t last_applied_sequence_ = 0;
    bool has_last_valid_ = false;
    int64_t last_valid_us_ = 0;
    bool has_last_tick_ = false;
    int64_t last_tick_us_ = 0;
    WaveformGenerator waveform_;
    double setpoint_A_[kCoils] = {};
    double output_A_[kCoils] = {};
};

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
