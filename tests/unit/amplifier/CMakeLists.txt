microsteer_add_gtest(microsteer_amplifier_tests
  SOURCES V1FrameParserTest.cpp V1PeerTest.cpp V1PeerWaveformTest.cpp RotatingWaveformTest.cpp
          HBridgeDriveTest.cpp
  LIBS microsteer_amplifier microsteer_coils_wire
  LABELS unit)
