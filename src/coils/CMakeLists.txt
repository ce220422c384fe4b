# coils: field to currents, limits, wire protocols, transports (termios, libusb), the amplifier driver.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_coils INTERFACE)
target_link_libraries(microsteer_coils INTERFACE microsteer_core PkgConfig::LIBUSB)
