#pragma once
// The hardware of an Arduino Mega 2560 wired as the lab's board (main_new_arduino): six
// H-bridges on the pins below, ACS712 current sensors on A0..A5, the USB serial port. This is
// the firmware's whole HAL: registers, pins and interrupts are here and nowhere else; what to
// put on them comes from the portable amplifier logic.
//
// Lab coil -> pins (main_new_arduino's Coil*_PWMR/PWML/ENR/ENL; the timer channel each pin is):
//   coil 1 +Y  PWMR D2 (OC3B)   PWML D3 (OC3C)   ENR D26  ENL D27
//   coil 2 +X  PWMR D44 (OC5C)  PWML D45 (OC5B)  ENR D24  ENL D25
//   coil 3 -Y  PWMR D6 (OC4A)   PWML D7 (OC4B)   ENR D22  ENL D23
//   coil 4 -X  PWMR D10 (OC2A)  PWML D9 (OC2B)   ENR D32  ENL D33
//   coil 5 +Z  PWMR D12 (OC1B)  PWML D11 (OC1A)  ENR D30  ENL D31
//   coil 6 -Z  PWMR D8 (OC4C)   PWML D46 (OC5A)  ENR D28  ENL D29
// PWM: timers 1..5 in 8-bit phase-correct mode at prescaler 1 (31.4 kHz), what the lab's
// analogWrite gives after its TCCRnB prescaler change. Timer 0 (which the lab leaves to
// millis) is this firmware's clock.

#include <stddef.h>
#include <stdint.h>

#include "microsteer/amplifier/portable/HBridgeDrive.h"

namespace microsteer {
namespace firmware {

class MegaBoard {
  public:
    // Outputs low and bridges inhibited before anything else, then timers, UART, ADC and the
    // hardware watchdog. One instance, in main().
    MegaBoard();
    MegaBoard(const MegaBoard&) = delete;
    MegaBoard& operator=(const MegaBoard&) = delete;

    // Microseconds since power-up, 4 µs resolution (Timer 0 at 250 kHz).
    int64_t now_us() const;

    // One byte from the host, if one has arrived (the receive interrupt buffers them).
    bool readByte(uint8_t& byte);
    // Queues bytes for the host; waits while the transmit buffer is full.
    void write(const uint8_t* bytes, size_t count);
    // Bytes lost because the receive buffer was full (the parser then sees a broken frame).
    uint32_t rxOverruns() const;

    // `lab_coil` 1..6: its two PWM legs. Anything else is ignored.
    void setBridge(uint8_t lab_coil, const amplifier::portable::HBridgeDrive& drive);
    // ENR/ENL of every bridge: high only while the amplifier is armed.
    void enableBridges(bool on);

    // Advances the current-sensor scan by at most one conversion; never waits.
    void pollCurrentSensors();
    // The last averaged reading of `lab_coil`'s ACS712 (sum of kSensorSamples ADC values).
    uint32_t sensorSum(uint8_t lab_coil) const;
    static constexpr uint8_t kSensorSamples = 5;  // readCurrentFast's default

    // Feeds the hardware watchdog (reset after 120 ms without: a hung MCU).
    void kickHardwareWatchdog();

  private:
    void setupOutputs();
    void setupPwm();
    void setupClock();
    void setupUart();
    void setupAdc();

    uint8_t adc_coil_ = 0;  // 0..5: lab coil 1..6 being sampled
    uint8_t adc_count_ = 0;
    uint32_t adc_accumulator_ = 0;
    uint32_t sensor_sum_[6] = {};
};

}  // namespace firmware
}  // namespace microsteer
