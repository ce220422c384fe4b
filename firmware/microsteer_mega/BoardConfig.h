#pragma once
// What this board is: the numbers a lab checks against its own rig before flashing
// (docs/firmware.md, "Before you flash"). Everything else is in the portable amplifier logic.

#include <stdint.h>

namespace microsteer {
namespace firmware {

// The lab's baud (main_new_arduino: Serial.begin(500000)); exact at 16 MHz with U2X (UBRR 3).
constexpr uint32_t kBaud = 500000;

// Each coil's current at 100 % duty: the H-bridge's supply voltage over the coil's resistance.
// The firmware drives open loop, duty = current / full scale, so this sets the current the
// host gets. 5 A is the range of the board's ACS712-5A sensors; measure your coils (duty 1,
// the current the ACS712 reports in STATUS) and put the figures here. Channel order +x, -x,
// +y, -y, +z, -z.
constexpr double kFullScale_A[6] = {5.0, 5.0, 5.0, 5.0, 5.0, 5.0};

// Protocol v1's watchdog: armed and no valid frame for this long -> every coil to zero.
constexpr int64_t kWatchdog_us = 200000;

// How fast the outputs follow a new setpoint, as the emulator's default.
constexpr double kSlew_A_per_s = 100.0;

// The fastest SET_WAVEFORM rotation accepted, in mHz. The waveform is rendered once a pass of
// the main loop (about 1 ms armed, docs/firmware.md), so 100 Hz is still ten samples a turn.
constexpr int32_t kWaveformMaxFrequency_mHz = 100000;

// 1.1: SET_WAVEFORM (the rotating field rendered on the board).
constexpr uint8_t kVersionMajor = 1;
constexpr uint8_t kVersionMinor = 1;
constexpr uint8_t kVersionPatch = 0;

}  // namespace firmware
}  // namespace microsteer
