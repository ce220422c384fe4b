microsteer_add_gtest(microsteer_vision_tests
  SOURCES RealDataTest.cpp SimulatedAccuracyTest.cpp
  LIBS microsteer_vision microsteer_sim opencv_imgcodecs
  LABELS unit)
target_include_directories(microsteer_vision_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
