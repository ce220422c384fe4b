microsteer_add_gtest(microsteer_pipeline_tests
  SOURCES
    HudLayoutTest.cpp
    FrameRateMeterTest.cpp
    LatencyWindowTest.cpp
    SessionTimingTest.cpp
    SpscRingTest.cpp
    LoopCoreSafetyTest.cpp
    LoopCoreSearchRegionTest.cpp
    PacedFrameSourceTest.cpp
    PathFileTest.cpp
    SettingsJsonTest.cpp
    EffectiveCoilLimitsTest.cpp
    SettingsRangesTest.cpp
    FieldModesTest.cpp
    TrackerSettingsForTest.cpp
  LIBS microsteer_pipeline
  LABELS unit)
target_include_directories(microsteer_pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/pipeline
  ${PROJECT_SOURCE_DIR}/tests)

# Replaces the global operator new to count allocations: its own executable.
microsteer_add_gtest(microsteer_pipeline_alloc_tests
  SOURCES LoopNoAllocationTest.cpp
  LIBS microsteer_pipeline microsteer_sim
  LABELS unit)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The replaced operator new/delete pair is malloc/free on purpose; GCC (sanitizer builds)
  # inlines it and reports a mismatch that does not exist.
  target_compile_options(microsteer_pipeline_alloc_tests PRIVATE -Wno-mismatched-new-delete)
endif()
target_include_directories(microsteer_pipeline_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/src/pipeline)
