microsteer_add_gtest(microsteer_closed_loop_tests
  SOURCES ClosedLoopTest.cpp TrialHarnessTest.cpp CliRunTest.cpp
  LIBS microsteer_pipeline
  LABELS integration
  TIMEOUT 900)
target_compile_definitions(microsteer_closed_loop_tests PRIVATE
  MICROSTEER_CLI_PATH="$<TARGET_FILE:microsteer-cli>")
add_dependencies(microsteer_closed_loop_tests microsteer-cli)
