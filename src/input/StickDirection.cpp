#include "microsteer/input/StickDirection.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace microsteer::input {

double axisFraction(std::int16_t raw) {
    // -32768 is one step further than +32767: clamp so full tilt is 1 either way.
    return std::clamp(static_cast<double>(raw) / 32767.0, -1.0, 1.0);
}

StickReading stickReading(double x_right, double y_down, double dead_zone) {
    const double zone = std::clamp(dead_zone, 0.0, 0.99);
    const double x = std::isfinite(x_right) ? x_right : 0.0;
    const double y_up = std::isfinite(y_down) ? -y_down : 0.0;
    const double radius = std::hypot(x, y_up);
    if (radius <= zone)
        return {};
    StickReading r;
    r.deflection = std::min((radius - zone) / (1.0 - zone), 1.0);
    double deg = std::atan2(y_up, x) * 180.0 / std::numbers::pi;
    if (deg <= -180.0)
        deg += 360.0;  // straight left is +180, as the compass has it
    r.direction_deg = deg;
    return r;
}

}  // namespace microsteer::input
