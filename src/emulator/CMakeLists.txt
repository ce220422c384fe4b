# microsteer-amp-emulator: wraps the portable amplifier logic around a pseudo-terminal.
add_executable(microsteer-amp-emulator main.cpp)
target_link_libraries(microsteer-amp-emulator PRIVATE microsteer_amplifier)
microsteer_target_defaults(microsteer-amp-emulator)
