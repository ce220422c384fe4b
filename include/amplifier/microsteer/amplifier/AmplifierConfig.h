#pragma once
// What a six-channel amplifier is: its limits, slew, watchdog, noise and which protocol it
// speaks. Portable: no OS types.

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "microsteer/coils/SerialTransferProtocol.h"
#include "microsteer/core/Coils.h"

namespace microsteer::amplifier {

// SerialTransfer: the lab's main_new_arduino firmware; SerialTransferMain2: its older main2
// (LabFirmware.h ports both).
enum class AmplifierProtocol { V1, SerialTransfer, SerialTransferMain2 };

struct AmplifierConfig {
    AmplifierProtocol protocol{AmplifierProtocol::V1};
    std::string firmware_name{"microsteer-emu"};
    std::uint8_t version_major{1};
    std::uint8_t version_minor{1};  // 1.1: SET_WAVEFORM
    std::uint8_t version_patch{0};
    // What the amplifier delivers and accepts per coil; a command above it is refused whole.
    CoilCurrents_A max_current_A{5.0, 5.0, 5.0, 5.0, 5.0, 5.0};
    // What HELLO reports as every coil's maximum, when it must differ from max_current_A: a
    // faulty firmware for the host's checks (-1000, 0 or an absurd value). Unset: max_current_A
    // in whole milliamperes, toward zero (a 1.5 mA amplifier reports 1 mA, never 2).
    std::optional<std::int32_t> hello_max_current_mA;
    double slew_A_per_s{100.0};
    // v1's SET_WAVEFORM: the fastest rotation accepted (either sense). The emulator renders a
    // waveform at its tick, every millisecond, so 100 Hz is ten samples a turn.
    double waveform_max_frequency_Hz{100.0};
    // False: a protocol 1.0 amplifier (set version_minor to 0 too), which answers SET_WAVEFORM
    // with NACK unknown type: the host must fall back to one SET_CURRENTS a frame.
    bool understands_waveform{true};
    // SerialTransfer firmware: the current each coil (host channel order) carries at duty 1,
    // the H-bridge fully on. The host's coils.full_scale_A should say the same.
    CoilCurrents_A full_scale_A{5.0, 5.0, 5.0, 5.0, 5.0, 5.0};
    // main_new_arduino's status period (its `millis() - lastSend >= 20`, line 767).
    std::chrono::microseconds status_period{std::chrono::milliseconds(20)};
    // v1 only: the SerialTransfer firmware has no watchdog, and neither does its emulation.
    std::chrono::microseconds watchdog{std::chrono::milliseconds(200)};
    // v1 only: a slow amplifier (one that checks its bridges before it arms). An ARM is acted
    // on and acknowledged only this long after the first one arrived (the host's resends keep
    // the deadline and only renew the sequence it acknowledges); meanwhile it stays disarmed
    // and answers everything else, and a DISARM cancels the ARM. Zero: at once.
    std::chrono::microseconds arm_reply_delay{0};
    double noise_sigma_A{0.002};
    // SerialTransfer, for tests and people watching: log every command whose slots differ
    // from the previous one ("slots: v0 v1 ..."), and the six coil outputs (host channels, A,
    // without noise) every `coil_log_period` ("coil outputs A: ..."). Off by default.
    bool log_slot_changes{false};
    std::optional<std::chrono::microseconds> coil_log_period;
    std::uint64_t seed{1};
    double ambient_C{25.0};
    double heating_C_per_A2{0.5};  // steady-state rise per A^2 summed over coils
};

}  // namespace microsteer::amplifier
