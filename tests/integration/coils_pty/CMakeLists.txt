# The amplifier driver against the real emulator executable over a real pseudo-terminal.
add_executable(microsteer-coils-pty-host CoilHostHelper.cpp)
target_link_libraries(microsteer-coils-pty-host PRIVATE microsteer_coils)
microsteer_target_defaults(microsteer-coils-pty-host)

# Like microsteer_add_gtest, plus RUN_SERIAL: these tests measure link behaviour in time and
# each starts processes; running them next to each other would only add noise.
add_executable(microsteer_coils_pty_tests ${PROJECT_SOURCE_DIR}/tests/support/ChildProcess.cpp
  CoilLinkPtyTest.cpp WakeupPtyTest.cpp WaveformPtyTest.cpp WaveformDriverPtyTest.cpp
  RollingSlotsPtyTest.cpp)
target_include_directories(microsteer_coils_pty_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(microsteer_coils_pty_tests PRIVATE microsteer_coils GTest::gtest
  GTest::gtest_main)
target_compile_definitions(microsteer_coils_pty_tests PRIVATE
  MICROSTEER_EMULATOR_EXE="$<TARGET_FILE:microsteer-amp-emulator>"
  MICROSTEER_PTY_HOST_EXE="$<TARGET_FILE:microsteer-coils-pty-host>")
microsteer_target_defaults(microsteer_coils_pty_tests)
add_dependencies(microsteer_coils_pty_tests microsteer-amp-emulator microsteer-coils-pty-host)
gtest_discover_tests(microsteer_coils_pty_tests
  DISCOVERY_MODE PRE_TEST
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 60 LABELS integration RUN_SERIAL TRUE)
