microsteer_add_gtest(microsteer_vision_tests
  SOURCES RealDataTest.cpp SimulatedAccuracyTest.cpp DetectorFormatsTest.cpp
    ${PROJECT_SOURCE_DIR}/src/cli/DetectCommand.cpp ${PROJECT_SOURCE_DIR}/src/cli/ArgParser.cpp
  LIBS microsteer_vision microsteer_sim opencv_imgcodecs opencv_videoio
  LABELS unit)
target_include_directories(microsteer_vision_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
