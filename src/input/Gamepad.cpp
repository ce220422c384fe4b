#include "microsteer/input/Gamepad.h"

#include <SDL.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "SdlControllerSubsystem.h"

namespace microsteer::input {

namespace {

struct ControllerCloser {
    void operator()(SDL_GameController* c) const { SDL_GameControllerClose(c); }
};
using ControllerHandle = std::unique_ptr<SDL_GameController, ControllerCloser>;

struct OpenController {
    SDL_JoystickID id;
    ControllerHandle handle;
};

}  // namespace

struct Gamepad::State {
    GamepadOptions options;
    SdlControllerSubsystem sdl;
    // In attach order: the first is the active one.
    std::vector<OpenController> open;
    // Devices that did not open: not retried until they are detached (a device without read
    // permission would otherwise be tried 60 times a second), with SDL's reason.
    std::vector<SDL_JoystickID> refused;
    std::string refused_error;
    // Joysticks without a controller mapping (ignored), until they are detached.
    std::vector<SDL_JoystickID> unmapped;

    void takeEvents(ButtonPresses& presses);
    void reconcile(GamepadReading& reading);
};

Gamepad::Gamepad(GamepadOptions options) : state_(std::make_unique<State>()) {
    state_->options = options;
}

Gamepad::~Gamepad() = default;

bool Gamepad::available() const {
    return state_->sdl.ok();
}

void Gamepad::State::takeEvents(ButtonPresses& presses) {
    // Presses come as events: a tap shorter than a poll period still counts (the Linux
    // driver reads every evdev event of the device in SDL_GameControllerUpdate). The whole
    // queue is drained so it never fills up: nothing else in the process uses SDL.
    std::array<SDL_Event, 64> events{};
    for (;;) {
        const int n = SDL_PeepEvents(events.data(), static_cast<int>(events.size()), SDL_GETEVENT,
                                     SDL_FIRSTEVENT, SDL_LASTEVENT);
        if (n <= 0)
            return;
        for (int i = 0; i < n; ++i) {
            const SDL_Event& e = events[static_cast<std::size_t>(i)];
            if (e.type != SDL_CONTROLLERBUTTONDOWN)
                continue;
            const auto it = std::find_if(open.begin(), open.end(), [&](const OpenController& c) {
                return c.id == e.cbutton.which;
            });
            if (it == open.end())
                continue;
            const bool active = it == open.begin();
            switch (e.cbutton.button) {
                case SDL_CONTROLLER_BUTTON_B:  // east
                    ++presses.stop;
                    break;
                case SDL_CONTROLLER_BUTTON_A:  // south
                    presses.arm += active ? 1 : 0;
                    break;
                case SDL_CONTROLLER_BUTTON_BACK:
                    presses.disarm += active ? 1 : 0;
                    break;
                default:
                    break;
            }
        }
    }
}

void Gamepad::State::reconcile(GamepadReading& reading) {
    std::erase_if(open, [](const OpenController& c) {
        return !SDL_GameControllerGetAttached(c.handle.get());
    });
    const auto has = [](const std::vector<SDL_JoystickID>& ids, SDL_JoystickID id) {
        return std::find(ids.begin(), ids.end(), id) != ids.end();
    };
    const int count = SDL_NumJoysticks();
    std::vector<SDL_JoystickID> present;
    for (int index = 0; index < count; ++index) {
        const SDL_JoystickID id = SDL_JoystickGetDeviceInstanceID(index);
        if (id < 0)
            continue;
        present.push_back(id);
        // Each device is looked at once: SDL_IsGameController searches its mapping database
        // (about 0.1 ms a device, measured), too much for every poll of the GUI thread.
        const bool opened = std::any_of(open.begin(), open.end(),
                                        [id](const OpenController& c) { return c.id == id; });
        if (opened || has(refused, id) || has(unmapped, id))
            continue;
        if (!SDL_IsGameController(index)) {
            unmapped.push_back(id);
            continue;
        }
        ControllerHandle handle(SDL_GameControllerOpen(index));
        if (handle) {
            open.push_back(OpenController{id, std::move(handle)});
        } else {
            refused.push_back(id);
            refused_error = SDL_GetError();
            SDL_ClearError();
        }
    }
    const auto gone = [&](SDL_JoystickID id) { return !has(present, id); };
    std::erase_if(refused, gone);
    std::erase_if(unmapped, gone);
    reading.unmapped_joysticks = static_cast<int>(unmapped.size());
    reading.refused_controllers = static_cast<int>(refused.size());
    if (!refused.empty())
        reading.refused_error = refused_error;
}

GamepadReading Gamepad::poll() {
    GamepadReading reading;
    State& s = *state_;
    if (!s.sdl.ok()) {
        reading.problem = s.sdl.error();
        return reading;
    }
    reading.available = true;
    // Reads the opened devices and detects attached and removed ones (posting their events);
    // no SDL_PumpEvents: there is no video subsystem to pump.
    SDL_GameControllerUpdate();
    s.takeEvents(reading.presses);
    // After the events: a controller that is gone has its last presses counted, one that is
    // new is opened for the next poll.
    s.reconcile(reading);
    if (s.open.empty())
        return reading;
    SDL_GameController* active = s.open.front().handle.get();
    reading.connected = true;
    const char* name = SDL_GameControllerName(active);
    reading.name = name && *name ? name : "unnamed controller";
    reading.other_controllers = static_cast<int>(s.open.size()) - 1;
    reading.left_stick =
        stickReading(axisFraction(SDL_GameControllerGetAxis(active, SDL_CONTROLLER_AXIS_LEFTX)),
                     axisFraction(SDL_GameControllerGetAxis(active, SDL_CONTROLLER_AXIS_LEFTY)),
                     s.options.dead_zone);
    return reading;
}

}  // namespace microsteer::input
