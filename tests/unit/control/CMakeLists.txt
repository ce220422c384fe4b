microsteer_add_gtest(microsteer_control_tests
  SOURCES
    PaperControllerTest.cpp
    PaperAsCodedControllerTest.cpp
    VelocityEstimatorTest.cpp
    OffsetEstimatorTest.cpp
    AxialOffsetTest.cpp
    CapOffsetFusionTest.cpp
    PathToolsTest.cpp
    PathPlannerTest.cpp
    SteeringControllerTest.cpp
    GoalCheckTest.cpp
    HandednessCheckTest.cpp
    ClosedLoopTrialsTest.cpp
  LIBS microsteer_control
  LABELS unit)

# Replaces the global operator new to count allocations: its own executable.
microsteer_add_gtest(microsteer_control_alloc_tests
  SOURCES NoAllocationTest.cpp
  LIBS microsteer_control
  LABELS unit)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The replaced operator new/delete pair is malloc/free on purpose; GCC (sanitizer builds)
  # inlines it and reports a mismatch that does not exist.
  target_compile_options(microsteer_control_alloc_tests PRIVATE -Wno-mismatched-new-delete)
endif()
target_include_directories(microsteer_control_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
