microsteer_add_gtest(microsteer_pipeline_tests
  SOURCES
    HudLayoutTest.cpp
    FrameRateMeterTest.cpp
    LatencyWindowTest.cpp
    LatestFrameSlotTest.cpp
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
