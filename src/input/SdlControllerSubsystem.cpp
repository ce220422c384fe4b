#include "SdlControllerSubsystem.h"

#include <SDL.h>

namespace microsteer::input {

namespace {

constexpr Uint32 kSubsystems = SDL_INIT_GAMECONTROLLER | SDL_INIT_JOYSTICK;

}  // namespace

SdlControllerSubsystem::SdlControllerSubsystem() {
    // Hints first: SDL reads them when the subsystem starts.
    // The app owns SIGINT and SIGTERM (they end it through its normal shutdown): SDL must not
    // install handlers of its own when its event subsystem starts.
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    // SDL has no window of ours, so it can never think it has the focus: the sticks and
    // buttons must count whatever window is in front.
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    // Buttons by position (south arms, east stops) on every pad: without this SDL swaps A/B
    // and X/Y on Nintendo pads to follow their printed labels.
    SDL_SetHint(SDL_HINT_GAMECONTROLLER_USE_BUTTON_LABELS, "0");
    if (SDL_InitSubSystem(kSubsystems) != 0) {
        error_ = SDL_GetError();
        if (error_.empty())
            error_ = "SDL_InitSubSystem failed";
        return;
    }
    ok_ = true;
    // SDL leaves harmless messages from its probing (e.g. a libudev symbol it looked for)
    // behind; a later error must not be read as one of them.
    SDL_ClearError();
}

SdlControllerSubsystem::~SdlControllerSubsystem() {
    if (ok_)
        SDL_QuitSubSystem(kSubsystems);
}

}  // namespace microsteer::input
