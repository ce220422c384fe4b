# The interface the loop and the simulator program against (CoilDriver, CoilStatus, CoilFault):
# headers only, so a simulated implementation needs neither libusb nor the transports.
add_library(microsteer_coils_interface INTERFACE)
microsteer_public_headers(microsteer_coils_interface coils_interface)
target_link_libraries(microsteer_coils_interface INTERFACE microsteer_core)

# coils: field to currents, limits, wire protocols, transports (termios, libusb), the amplifier driver.
# The wire codecs (protocol v1, SerialTransfer, CRCs): pure functions over bytes with no OS
# calls, shared by the host driver (microsteer_coils) and the portable amplifier logic.
add_library(microsteer_coils_wire STATIC
  Crc.cpp
  ProtocolV1.cpp
  SerialTransferProtocol.cpp
  SerialTransferRollingField.cpp
)
target_link_libraries(microsteer_coils_wire PUBLIC microsteer_core)
microsteer_public_headers(microsteer_coils_wire coils_wire)
microsteer_target_defaults(microsteer_coils_wire)

# Field to currents (actuation model, limiters, camera-to-coil frame, calibration fit): pure
# maths over core + Eigen (+ JSON for the calibration files), no devices; part of microsteer_coils.
add_library(microsteer_coils_model STATIC
  ActuationModel.cpp
  CalibrationFullScale.cpp
  CalibrationFit.cpp
  CameraToCoilFrame.cpp
  CameraFrameFit.cpp
  CurrentLimiter.cpp
  CurrentLimits.cpp
  FieldCommander.cpp
  SlewRateLimiter.cpp
)
target_link_libraries(microsteer_coils_model PUBLIC microsteer_core nlohmann_json::nlohmann_json
  Eigen3::Eigen)
microsteer_public_headers(microsteer_coils_model coils_model)
microsteer_target_defaults(microsteer_coils_model)

add_library(microsteer_coils STATIC
  AmplifierDriver.cpp
  AmplifierIoSession.cpp
  AmplifierHello.cpp
  DeviceListing.cpp
  InMemoryTransport.cpp
  IoWakeup.cpp
  LibusbCdcTransport.cpp
  LinuxCustomBaud.cpp
  OpenAmplifier.cpp
  PosixSerialTransport.cpp
  RenderedWaveform.cpp
  SerialTransferLink.cpp
  V1Link.cpp
)
target_link_libraries(microsteer_coils PUBLIC microsteer_core microsteer_coils_interface microsteer_coils_model microsteer_coils_wire PkgConfig::LIBUSB
  nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads)
microsteer_public_headers(microsteer_coils coils)
microsteer_target_defaults(microsteer_coils)
