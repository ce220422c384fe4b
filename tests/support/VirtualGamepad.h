#pragma once
// A gamepad that is not there: SDL's virtual joystick, attached as a game controller (SDL gives
// it a standard mapping: buttons and axes in SDL_GameControllerButton/Axis order), so the
// gamepad code runs on a machine with no /dev/input, as CI is. Needs no hint or environment
// variable (SDL 2.26). Holds its own reference on SDL's joystick subsystem, so it may outlive
// or predate the code under test. The test links SDL2 itself.

#include <SDL.h>

#include <string>

namespace microsteer::test {

// Whether SDL sees any joystick now (a real one on a developer's machine would make the
// tests' counts wrong: they skip then).
inline int sdlJoysticksPresent() {
    if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0)
        return -1;
    SDL_JoystickUpdate();
    const int n = SDL_NumJoysticks();
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
    return n;
}

class VirtualGamepad {
  public:
    explicit VirtualGamepad(const std::string& name = "Virtual test pad") : name_(name) {
        if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0) {
            error_ = SDL_GetError();
            return;
        }
        subsystem_ = true;
        SDL_VirtualJoystickDesc desc{};
        desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
        desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
        desc.naxes = SDL_CONTROLLER_AXIS_MAX;
        desc.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
        desc.name = name_.c_str();
        const int index = SDL_JoystickAttachVirtualEx(&desc);
        if (index < 0) {
            error_ = SDL_GetError();
            return;
        }
        // The axes and buttons are set through an opened handle.
        joystick_ = SDL_JoystickOpen(index);
        if (!joystick_) {
            error_ = SDL_GetError();
            SDL_JoystickDetachVirtual(index);
            return;
        }
        id_ = SDL_JoystickInstanceID(joystick_);
    }
    ~VirtualGamepad() {
        detach();
        if (subsystem_)
            SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
    }
    VirtualGamepad(const VirtualGamepad&) = delete;
    VirtualGamepad& operator=(const VirtualGamepad&) = delete;

    bool attached() const { return joystick_ != nullptr; }
    const std::string& error() const { return error_; }

    // Raw axis values as a controller reports them: x right, y DOWN, -32768..32767.
    void setLeftStick(int x, int y_down) {
        setAxis(SDL_CONTROLLER_AXIS_LEFTX, x);
        setAxis(SDL_CONTROLLER_AXIS_LEFTY, y_down);
    }
    void setAxis(SDL_GameControllerAxis axis, int value) {
        if (joystick_)
            SDL_JoystickSetVirtualAxis(joystick_, axis, static_cast<Sint16>(value));
    }
    void setButton(SDL_GameControllerButton button, bool down) {
        if (joystick_)
            SDL_JoystickSetVirtualButton(joystick_, button, down ? 1 : 0);
    }

    // Unplugs it (the code under test sees it gone at its next update).
    void detach() {
        if (!joystick_)
            return;
        for (int i = 0; i < SDL_NumJoysticks(); ++i) {
            if (SDL_JoystickGetDeviceInstanceID(i) == id_) {
                SDL_JoystickDetachVirtual(i);
                break;
            }
        }
        SDL_JoystickClose(joystick_);
        joystick_ = nullptr;
    }

  private:
    std::string name_;
    std::string error_;
    bool subsystem_{false};
    SDL_Joystick* joystick_{nullptr};
    SDL_JoystickID id_{-1};
};

}  // namespace microsteer::test
