microsteer_add_gtest(microsteer_sim_tests
  SOURCES WorldTest.cpp MagneticModelTest.cpp NearWallTest.cpp ChamberTest.cpp BrightFieldRendererTest.cpp
    RealisticFramesTest.cpp RealismMetricsTest.cpp SimulatedMicroscopeTest.cpp SimulatedCoilsTest.cpp
    CameraMountTest.cpp RollingTest.cpp
  LIBS microsteer_sim microsteer_coils_model opencv_imgcodecs
  LABELS unit)
target_include_directories(microsteer_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
