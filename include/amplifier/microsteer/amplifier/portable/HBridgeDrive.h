#pragma once
// A coil current as the two PWM legs of the lab's H-bridge (main_new_arduino's set1..set6):
// duty = current / full-scale current, clamped to [-1, 1]; a positive duty drives the R leg
// (PWMR) at |duty|*255 with L at 0, a negative one the L leg, zero both legs at 0. |duty|*255
// is truncated toward zero as the lab's analogWrite(abs(DC)*255) does, so the PWM never
// delivers more than the current asked for. Portable C++14 (see V1FrameParser.h).

#include <stdint.h>

namespace microsteer {
namespace amplifier {
namespace portable {

struct HBridgeDrive {
    uint8_t pwm_r;     // compare value of the PWMR leg: current flows the positive way
    uint8_t pwm_l;     // compare value of the PWML leg: current flows the negative way
    int8_t direction;  // +1 or -1, the sign the lab gives the current sensor's reading (+1 at 0)
};

// `full_scale_A`: the coil's current at 100 % duty (supply voltage / coil resistance). A NaN
// current, or a full scale that is not above zero, drives nothing.
HBridgeDrive hBridgeDriveFor(double current_A, double full_scale_A);

// The lab's ACS712-5A reading (readCurrentFast): the mean of `samples` 10-bit ADC values,
// 4.93 V reference, 2.52 V at zero current, 185 mV/A, signed by the bridge's direction.
double acs712Current_A(uint32_t adc_sum, uint8_t samples, int8_t direction);

// Nearest milliampere, saturated to int32, NaN as 0 (what STATUS reports).
int32_t nearestMilliamps(double current_A);

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
