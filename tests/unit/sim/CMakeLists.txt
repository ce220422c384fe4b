microsteer_add_gtest(microsteer_sim_tests
  SOURCES WorldTest.cpp MagneticModelTest.cpp NearWallTest.cpp ChamberTest.cpp BrightFieldRendererTest.cpp SimulatedMicroscopeTest.cpp SimulatedCoilsTest.cpp CameraMountTest.cpp RollingTest.cpp
  LIBS microsteer_sim microsteer_coils_model
  LABELS unit)
