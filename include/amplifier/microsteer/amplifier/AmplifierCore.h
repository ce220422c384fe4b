#pragma once
// The amplifier side of the coil link with no OS calls: bytes in (receive), bytes out
// (takeOutput), time advanced by the caller (tick). The emulator wraps it around a
// pseudo-terminal. Protocol v1 and the coil outputs are portable::V1Peer, the very code the
// ATmega2560 firmware runs (firmware/microsteer_mega, docs/firmware.md); this class adds what
// only a simulated amplifier has: the event log as text, measurement noise, a temperature
// model, fault injection and the SerialTransfer profile.
//
// Protocol v1 behaviour: HELLO -> HELLO_REPLY; ARM clears latched faults and arms;
// SET_CURRENTS (armed, within limits) sets the setpoints, which the outputs follow at the
// slew limit; SET_WAVEFORM plays a rotating field rendered at every tick, phase-continuous
// across waveforms (portable/RotatingWaveform.h); DISARM zeroes every coil at once;
// STATUS_REQUEST -> STATUS; any other type -> NACK. Every valid frame feeds the watchdog: armed and
// no valid frame for `watchdog` -> every coil zeroed, disarmed, WatchdogExpired latched.
// SerialTransfer behaviour: the lab's firmware as LabFirmware ports it. Each good packet
// replaces its action[] slots; every tick runs its loop(), whose coil duties (PWM, 1/255 steps)
// times full_scale_A are the coil setpoints; no limits, no arming, no watchdog.
// main_new_arduino streams six ACS712 readings every 20 ms whatever the host does; main2 never
// sends a byte.

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "microsteer/amplifier/AmplifierConfig.h"
#include "microsteer/amplifier/AmplifierEvent.h"
#include "microsteer/amplifier/LabFirmware.h"
#include "microsteer/amplifier/portable/V1Peer.h"
#include "microsteer/coils/ProtocolV1.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace microsteer::amplifier {

class AmplifierCore {
  public:
    using Micros = std::chrono::microseconds;

    explicit AmplifierCore(AmplifierConfig config);
    // The peer holds a reference to this object's I/O adapter: it stays where it is built.
    AmplifierCore(const AmplifierCore&) = delete;
    AmplifierCore& operator=(const AmplifierCore&) = delete;

    void receive(std::span<const std::uint8_t> bytes, Micros now);
    void tick(Micros now);
    std::vector<std::uint8_t> takeOutput();
    std::vector<AmplifierEvent> takeEvents();

    bool armed() const { return peer_.armed(); }
    CoilCurrents_A output_A() const;
    CoilCurrents_A measured_A();
    std::uint32_t faultFlags() const { return peer_.faultFlags(); }
    std::uint64_t rxErrors() const;
    // The SerialTransfer firmware's state (nullptr for protocol v1): its slots and coil drives.
    const LabFirmware* labFirmware() const { return lab_firmware_ ? &*lab_firmware_ : nullptr; }

    // Fault injection (the emulator's flags).
    void injectOvercurrentAt(Micros at, std::size_t channel);
    void injectOpenCoilAt(Micros at, std::size_t channel);  // that coil then measures ~0 A
    void setDropEvery(std::uint32_t n);                     // ignore every n-th valid frame

  private:
    // The peer's surroundings in the emulator: replies into output_, STATUS from the noisy
    // measurement and the temperature model, events as the log's text.
    class PeerIo : public portable::V1PeerIo {
      public:
        explicit PeerIo(AmplifierCore& core) : core_(core) {}
        void write(const std::uint8_t* bytes, std::size_t count) override;
        void measure(std::int32_t measured_mA[portable::kCoils],
                     std::int16_t& temperature_cC) override;
        void onEvent(portable::PeerEvent event, std::int64_t at_us, std::int64_t value) override;

      private:
        AmplifierCore& core_;
    };
    // Frames from the peer's parser, through the drop-every fault, into the peer.
    class FrameGate : public portable::V1FrameSink {
      public:
        explicit FrameGate(AmplifierCore& core) : core_(core) {}
        void onFrame(const portable::V1Frame& frame) override;

      private:
        AmplifierCore& core_;
    };

    void handleSerialTransfer(const coils::serialtransfer::Packet& packet, Micros now);
    // AmplifierConfig::arm_reply_delay: true when `frame` is an ARM held back (or a DISARM
    // cancelled one, which then goes on to the peer); releaseHeldArm() hands it over when due.
    bool holdArm(const portable::V1Frame& frame);
    void releaseHeldArm(Micros now);
    void runLabFirmware(Micros now);
    void monitorSlots(const coils::serialtransfer::Packet& packet, Micros now);
    void monitorCoilOutputs(Micros now);
    void log(Micros at, AmplifierEventKind kind, std::string text);
    bool dropThisOne();
    void logWaveform(const portable::V1Frame& frame, bool accepted);
    void noteWaveformStopped();

    AmplifierConfig config_;
    PeerIo peer_io_{*this};
    portable::V1Peer peer_;
    portable::V1FrameParser v1_parser_;
    FrameGate frame_gate_{*this};
    coils::serialtransfer::Decoder st_decoder_;
    std::optional<LabFirmware> lab_firmware_;
    std::optional<Micros> last_status_sent_;
    std::vector<std::uint8_t> last_slots_;  // config_.log_slot_changes
    std::optional<Micros> last_coil_log_;   // config_.coil_log_period
    std::optional<portable::V1Frame> held_arm_;  // the newest ARM held back, and when it is due
    Micros held_arm_due_{0};
    std::vector<std::uint8_t> output_;
    std::vector<AmplifierEvent> events_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> noise_{0.0, 1.0};

    bool connected_{false};
    bool waveform_was_playing_{false};
    std::optional<Micros> last_tick_;
    double temperature_C_{25.0};

    std::optional<Micros> overcurrent_at_;
    std::size_t overcurrent_channel_{0};
    bool overcurrent_fired_{false};
    std::optional<Micros> open_coil_at_;
    std::size_t open_coil_channel_{0};
    Micros now_{0};
    std::uint32_t drop_every_{0};
    std::uint64_t valid_frames_{0};
};

}  // namespace microsteer::amplifier
