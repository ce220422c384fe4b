microsteer_add_gtest(microsteer_closed_loop_tests
  SOURCES
    ClosedLoopTest.cpp
    TrialHarnessTest.cpp
    CliRunTest.cpp
    CliEmulatorTest.cpp
    CliAbsurdInputTest.cpp
    CliStallTest.cpp
    EventLogTest.cpp
    CameraFrameTest.cpp
    CliFieldModesTest.cpp
    LabFirmwareSteeringTest.cpp
    DeviceRenderedRollingTest.cpp
    SlowArmTest.cpp
    EmulatorOnPtyTest.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/ChildProcess.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/EmulatorOnPty.cpp
  LIBS microsteer_pipeline
  LABELS integration
  TIMEOUT 900)
target_include_directories(microsteer_closed_loop_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(microsteer_closed_loop_tests PRIVATE
  MICROSTEER_CLI_PATH="$<TARGET_FILE:microsteer-cli>"
  MICROSTEER_EMULATOR_EXE="$<TARGET_FILE:microsteer-amp-emulator>")
add_dependencies(microsteer_closed_loop_tests microsteer-cli microsteer-amp-emulator)
