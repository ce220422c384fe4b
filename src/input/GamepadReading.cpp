#include "microsteer/input/GamepadReading.h"

namespace microsteer::input {

std::string describeGamepad(const GamepadReading& r) {
    if (!r.available)
        return "Gamepad: unavailable (" + (r.problem.empty() ? std::string("unknown") : r.problem) +
               ")";
    std::string text = "Gamepad: " + (r.connected ? r.name : std::string("none"));
    std::string notes;
    const auto note = [&notes](const std::string& n) { notes += notes.empty() ? n : "; " + n; };
    if (r.other_controllers > 0)
        note("+" + std::to_string(r.other_controllers) + " more: STOP only");
    if (r.unmapped_joysticks > 0)
        note(std::to_string(r.unmapped_joysticks) +
             (r.unmapped_joysticks == 1 ? " joystick" : " joysticks") +
             " without a controller mapping");
    if (r.refused_controllers > 0)
        note(std::to_string(r.refused_controllers) + " could not be opened" +
             (r.refused_error.empty() ? std::string() : ": " + r.refused_error));
    return notes.empty() ? text : text + " (" + notes + ")";
}

}  // namespace microsteer::input
