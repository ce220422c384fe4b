#pragma once
// A thumbstick's position as a direction and a deflection. The field's direction is counted
// counter-clockwise from +x with +y up (the lab frame, as the compass shows it), while a
// controller's y axis points down (pushed up reads negative), so "up on the stick" is +90°.

#include <cstdint>
#include <optional>

namespace microsteer::input {

// Of full tilt: the stick must leave a circle this large before it points anywhere. About
// XInput's recommended left-stick dead zone (7849/32767 = 0.24), so a worn stick's rest
// position or a thumb resting on it never turns the field.
inline constexpr double kDefaultDeadZone = 0.25;

struct StickReading {
    // Counter-clockwise from +x, +y up, in (-180, 180]; none inside the dead zone.
    std::optional<double> direction_deg;
    // 0 inside the dead zone, rising linearly to 1 at full tilt (clamped: a square gate's
    // corners read more than full tilt).
    double deflection{0.0};
};

// One axis as SDL reports it (-32768..32767) as a fraction of full tilt in [-1, 1].
double axisFraction(std::int16_t raw);

// x right, y DOWN (as the controller reports them), each in [-1, 1]; dead_zone in [0, 1).
StickReading stickReading(double x_right, double y_down, double dead_zone = kDefaultDeadZone);

}  // namespace microsteer::input
