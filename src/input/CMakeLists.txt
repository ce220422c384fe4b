# input: the gamepad, through SDL2's game-controller subsystem (polled; no window, no video, no
# audio). SDL2 stays private: no public header of input includes it, so no other part calls
# SDL itself (tests/walls checks that the GUI cannot see SDL.h).
add_library(microsteer_input STATIC
  Gamepad.cpp
  GamepadReading.cpp
  SdlControllerSubsystem.cpp
  StickDirection.cpp
)
target_link_libraries(microsteer_input PRIVATE PkgConfig::SDL2)
microsteer_public_headers(microsteer_input input)
microsteer_target_defaults(microsteer_input)
