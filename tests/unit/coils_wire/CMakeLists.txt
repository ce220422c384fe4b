microsteer_add_gtest(microsteer_coils_wire_tests
  SOURCES CrcTest.cpp ProtocolV1Test.cpp SerialTransferProtocolTest.cpp AmplifierCoreTest.cpp
          AmplifierDriverInMemoryTest.cpp AmplifierIoStateTest.cpp WireLimitPropertyTest.cpp
          AmplifierLimitsTest.cpp CoilFaultTextTest.cpp LabFirmwareTest.cpp
          SerialTransferRollingFieldTest.cpp
  LIBS microsteer_coils microsteer_amplifier
  LABELS unit)
