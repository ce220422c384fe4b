# Field to currents: model, limiters, frame, commander, calibration fit, and the
# calibrate-coils command (compiled in from src/cli so its exit codes are tested directly).
microsteer_add_gtest(microsteer_coils_model_tests
  SOURCES
    ActuationModelTest.cpp
    CurrentLimitsTest.cpp
    CurrentLimiterTest.cpp
    SlewRateLimiterTest.cpp
    CameraToCoilFrameTest.cpp
    CameraFrameFitTest.cpp
    FieldCommanderTest.cpp
    FieldCommanderWaveformTest.cpp
    CalibrationFitTest.cpp
    CalibrateCoilsCommandTest.cpp
    CalibrationFullScaleTest.cpp
    ${PROJECT_SOURCE_DIR}/src/cli/CalibrateCoilsCommand.cpp
    ${PROJECT_SOURCE_DIR}/src/cli/ArgParser.cpp
    ${PROJECT_SOURCE_DIR}/src/cli/ProgressLine.cpp
  LIBS microsteer_coils_model nlohmann_json::nlohmann_json
  LABELS unit
  TIMEOUT 120)
target_include_directories(microsteer_coils_model_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)

# Replaces the global operator new to count allocations: its own executable.
microsteer_add_gtest(microsteer_coils_model_alloc_tests
  SOURCES NoAllocationTest.cpp
  LIBS microsteer_coils_model
  LABELS unit)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The replaced operator new/delete pair is malloc/free on purpose; GCC (sanitizer builds)
  # inlines it and reports a mismatch that does not exist.
  target_compile_options(microsteer_coils_model_alloc_tests PRIVATE -Wno-mismatched-new-delete)
endif()
