#pragma once
// The gamepad, polled: SDL2's game-controller subsystem only (never video or audio, no window,
// no event thread). Each poll() updates SDL's controllers, picks up a controller attached
// since (hot-plug) and lets go of one removed, and returns what the active one says. A missing
// device, a subsystem that does not start or a device that does not open are states of the
// reading (GamepadReading::available, connected, refused_*), never exceptions.
//
// The active controller is the first one attached that is still attached; a second one is
// opened too, but only its STOP counts (a STOP button must work on whichever pad is in hand;
// the field direction and Arm stay with one pad so two pads never fight). When the active one
// goes, the next in attach order takes over.
//
// SDL's event queue is the process's: one Gamepad at a time per process, polled from one
// thread. It is the only SDL user in microsteer.

#include <memory>

#include "microsteer/input/GamepadReading.h"
#include "microsteer/input/StickDirection.h"

namespace microsteer::input {

struct GamepadOptions {
    double dead_zone{kDefaultDeadZone};  // of full tilt, [0, 1)
};

class Gamepad {
  public:
    explicit Gamepad(GamepadOptions options = {});
    ~Gamepad();
    Gamepad(const Gamepad&) = delete;
    Gamepad& operator=(const Gamepad&) = delete;

    // SDL's controller subsystem is up (else every reading says why not).
    bool available() const;
    GamepadReading poll();

  private:
    struct State;
    std::unique_ptr<State> state_;
};

}  // namespace microsteer::input
