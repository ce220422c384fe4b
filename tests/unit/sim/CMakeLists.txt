microsteer_add_gtest(microsteer_sim_tests
  SOURCES WorldTest.cpp ChamberTest.cpp BrightFieldRendererTest.cpp RealisticFramesTest.cpp SimulatedMicroscopeTest.cpp SimulatedCoilsTest.cpp
  LIBS microsteer_sim
  LABELS unit)
