# The gamepad part: the stick's geometry, the status line, and the poller on SDL's virtual
# joysticks (tests/support/VirtualGamepad.h: no /dev/input needed). The tests link SDL2 to
# attach the virtual pads; the part itself keeps it private.
microsteer_add_gtest(microsteer_input_tests
  SOURCES StickDirectionTest.cpp GamepadReadingTest.cpp GamepadTest.cpp
  LIBS microsteer_input PkgConfig::SDL2
  LABELS unit)
target_include_directories(microsteer_input_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
