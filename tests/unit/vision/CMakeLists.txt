microsteer_add_gtest(microsteer_vision_tests
  SOURCES RealDataTest.cpp SimulatedAccuracyTest.cpp DetectorFormatsTest.cpp RobotTrackerLostTest.cpp
    DetectorGoldenTest.cpp SettingsEstimatorTest.cpp ScaledCameraDataTest.cpp
    AutoSettingsRealDataTest.cpp RealisticFramesDetectionTest.cpp TwoBandDetectionTest.cpp
    detector/ChannelSelectorTest.cpp detector/BackgroundEstimatorTest.cpp detector/CandidateMapTest.cpp
    detector/PeakFinderTest.cpp detector/ConnectedRegionTest.cpp detector/RefinerTest.cpp
    detector/DuplicateMergerTest.cpp
  LIBS microsteer_vision microsteer_sim opencv_imgcodecs opencv_videoio
  LABELS unit)
target_include_directories(microsteer_vision_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Replaces the global operator new to count allocations: its own executable.
microsteer_add_gtest(microsteer_vision_alloc_tests
  SOURCES NoAllocationTest.cpp
  LIBS microsteer_vision microsteer_sim opencv_imgproc
  LABELS unit)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The replaced operator new/delete pair is malloc/free on purpose; GCC (sanitizer builds)
  # inlines it and reports a mismatch that does not exist.
  target_compile_options(microsteer_vision_alloc_tests PRIVATE -Wno-mismatched-new-delete)
endif()
target_include_directories(microsteer_vision_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
