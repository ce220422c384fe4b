microsteer_add_gtest(microsteer_control_tests
  SOURCES PaperControllerTest.cpp
  LIBS microsteer_control
  LABELS unit)
