microsteer_add_gtest(microsteer_sim_tests
  SOURCES WorldTest.cpp ChamberTest.cpp BrightFieldRendererTest.cpp RealisticFramesTest.cpp
    RealismMetricsTest.cpp SimulatedMicroscopeTest.cpp SimulatedCoilsTest.cpp
  LIBS microsteer_sim opencv_imgcodecs
  LABELS unit)
target_include_directories(microsteer_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
