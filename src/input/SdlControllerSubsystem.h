#pragma once
// SDL2's game-controller subsystem (with the joystick and event subsystems it brings), held
// for the lifetime of this object: SDL counts each init, so several holders may overlap.

#include <string>

namespace microsteer::input {

class SdlControllerSubsystem {
  public:
    SdlControllerSubsystem();
    ~SdlControllerSubsystem();
    SdlControllerSubsystem(const SdlControllerSubsystem&) = delete;
    SdlControllerSubsystem& operator=(const SdlControllerSubsystem&) = delete;

    bool ok() const { return ok_; }
    // SDL's message when it did not start.
    const std::string& error() const { return error_; }

  private:
    bool ok_{false};
    std::string error_;
};

}  // namespace microsteer::input
