microsteer_add_gtest(microsteer_coils_wire_tests
  SOURCES CrcTest.cpp ProtocolV1Test.cpp SerialTransferProtocolTest.cpp
  LIBS microsteer_coils_wire
  LABELS unit)
