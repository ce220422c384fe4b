#include "microsteer/amplifier/portable/HBridgeDrive.h"

namespace microsteer {
namespace amplifier {
namespace portable {

HBridgeDrive hBridgeDriveFor(double current_A, double full_scale_A) {
    HBridgeDrive off = {0, 0, 1};
    // Written so that a NaN fails every comparison and drives nothing.
    if (!(full_scale_A > 0.0) || !(current_A > 0.0 || current_A < 0.0))
        return off;
    double duty = current_A / full_scale_A;
    if (duty > 1.0)
        duty = 1.0;
    if (duty < -1.0)
        duty = -1.0;
    const double magnitude = duty > 0.0 ? duty : -duty;
    const uint8_t pwm = static_cast<uint8_t>(magnitude * 255.0);  // truncation toward zero
    if (duty > 0.0)
        return HBridgeDrive{pwm, 0, 1};
    return HBridgeDrive{0, pwm, -1};
}

double acs712Current_A(uint32_t adc_sum, uint8_t samples, int8_t direction) {
    if (samples == 0)
        return 0.0;
    const double raw = static_cast<double>(adc_sum) / samples;
    const double volts = raw * 4.93 / 1023.0;
    return (volts - 2.52) / 0.185 * direction;
}

int32_t nearestMilliamps(double current_A) {
    const double mA = current_A * 1000.0;
    if (!(mA == mA))
        return 0;
    if (mA >= 2147483647.0)
        return 2147483647;
    if (mA <= -2147483648.0)
        return -2147483647 - 1;
    // Half away from zero, as std::round; the fraction is exact, so 0.49999999999999994 stays 0
    // (adding 0.5 before truncating would round it up).
    const int32_t whole = static_cast<int32_t>(mA);  // toward zero
    const double fraction = mA - whole;
    if (fraction >= 0.5)
        return whole + 1;
    if (fraction <= -0.5)
        return whole - 1;
    return whole;
}

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
