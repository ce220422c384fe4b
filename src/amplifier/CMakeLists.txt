# amplifier: the amplifier-side logic (protocol v1 peer, limits, slew, watchdog, faults), in
# portable C++ with no OS calls, so it could run on a microcontroller. core + the wire codecs.
add_library(microsteer_amplifier STATIC
  AmplifierCore.cpp
  AmplifierEvent.cpp
  LabFirmware.cpp
  # The part the ATmega2560 firmware compiles too (firmware/microsteer_mega): C++14, no std::.
  portable/HBridgeDrive.cpp
  portable/LabBoardWiring.cpp
  portable/V1FrameParser.cpp
  portable/RotatingWaveform.cpp
  portable/V1Peer.cpp
)
target_link_libraries(microsteer_amplifier PUBLIC microsteer_core microsteer_coils_interface
  microsteer_coils_wire)
microsteer_public_headers(microsteer_amplifier amplifier)
microsteer_target_defaults(microsteer_amplifier)
