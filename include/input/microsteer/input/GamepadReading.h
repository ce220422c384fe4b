#pragma once
// What one poll of the gamepad says: whether a controller is there and which, its left stick,
// and the button presses since the previous poll. A value type with no SDL in it.

#include <string>

#include "microsteer/input/StickDirection.h"

namespace microsteer::input {

// Buttons by position, the same on every layout (SDL is told not to swap Nintendo's labels):
//   south (Xbox A, PlayStation cross)   = Arm
//   east  (Xbox B, PlayStation circle)  = STOP
//   Back  (Xbox View/Back, Select)      = Disarm
// STOP counts from every attached controller; everything else from the active one only.
struct ButtonPresses {
    int arm{0};
    int stop{0};
    int disarm{0};
    bool any() const { return arm > 0 || stop > 0 || disarm > 0; }
};

struct GamepadReading {
    // SDL's controller subsystem came up; when not, `problem` says why (and nothing else is
    // set): no gamepad this session, the rest of the app carries on.
    bool available{false};
    std::string problem;
    // The active controller: the first one attached that is still attached.
    bool connected{false};
    std::string name;
    StickReading left_stick;
    // Edge-triggered: each press counts once, in the poll after it happened.
    ButtonPresses presses;
    // Other attached game controllers (only their STOP counts), joysticks SDL has no
    // controller mapping for (ignored), and controllers that would not open (e.g. no
    // permission on the device), with the last such error.
    int other_controllers{0};
    int unmapped_joysticks{0};
    int refused_controllers{0};
    std::string refused_error;
};

// One status line: "Gamepad: none", "Gamepad: Xbox 360 Controller", "Gamepad: Xbox 360
// Controller (+1 more: STOP only)", "Gamepad: unavailable (…)", "Gamepad: none (1 joystick
// without a controller mapping)", "Gamepad: none (1 could not be opened: …)".
std::string describeGamepad(const GamepadReading& reading);

}  // namespace microsteer::input
