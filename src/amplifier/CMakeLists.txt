# amplifier: the amplifier-side logic (protocol v1 peer, limits, slew, watchdog, faults), in
# portable C++ with no OS calls, so it could run on a microcontroller. core only.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_amplifier INTERFACE)
target_link_libraries(microsteer_amplifier INTERFACE microsteer_core)
