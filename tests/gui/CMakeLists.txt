# GUI tests: Qt Test on the offscreen platform (no display needed), label gui.
find_package(Qt6 REQUIRED COMPONENTS Test)

# microsteer_add_qtest(<name> SOURCES ... [LIBS ...] [TIMEOUT s])
function(microsteer_add_qtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE microsteer_ui Qt6::Test ${T_LIBS})
  target_compile_definitions(${name} PRIVATE MICROSTEER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MICROSTEER_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  microsteer_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS gui TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
endfunction()

microsteer_add_qtest(gui_view_transform SOURCES ViewTransformTest.cpp)
microsteer_add_qtest(gui_overlay_painter SOURCES OverlayPainterTest.cpp)
microsteer_add_qtest(gui_main_window SOURCES MainWindowTest.cpp FakeLoop.h LIBS opencv_imgproc)
microsteer_add_qtest(gui_panels SOURCES PanelsTest.cpp FakeLoop.h LIBS opencv_imgproc)
microsteer_add_qtest(gui_field_modes SOURCES FieldModePanelTest.cpp FakeLoop.h LIBS opencv_imgproc)
microsteer_add_qtest(gui_tracking_panel SOURCES TrackingPanelTest.cpp FakeLoop.h
  LIBS opencv_imgproc opencv_videoio)
microsteer_add_qtest(gui_record SOURCES RecordTest.cpp)
microsteer_add_qtest(gui_closed_loop_window SOURCES ClosedLoopWindowTest.cpp LIBS opencv_imgproc
  TIMEOUT 120)
microsteer_add_qtest(gui_device_panels SOURCES DevicePanelsTest.cpp FakeLoop.h LIBS opencv_imgproc)
microsteer_add_qtest(gui_app_session SOURCES AppSessionTest.cpp)
microsteer_add_qtest(gui_window_state SOURCES WindowStateTest.cpp FakeLoop.h LIBS opencv_imgproc)
# Issue 20: the window never shows a state that is not true, on the real loop.
microsteer_add_qtest(gui_window_truth SOURCES WindowTruthTest.cpp TIMEOUT 240)
microsteer_add_qtest(gui_last_session SOURCES LastSessionTest.cpp FakeLoop.h LIBS opencv_imgproc)

# The real executable under Xvfb (xvfb-run and xauth come from scripts/deps.sh).
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME gui_smoke_xvfb
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.sh $<TARGET_FILE:microsteer>
            ${CMAKE_CURRENT_BINARY_DIR}/smoke)
  set_tests_properties(gui_smoke_xvfb PROPERTIES LABELS gui TIMEOUT 60)
endif()
# The gamepad on SDL's virtual joysticks (no /dev/input needed); links SDL2 to attach them.
microsteer_add_qtest(gui_gamepad SOURCES GamepadWindowTest.cpp FakeLoop.h
  LIBS opencv_imgproc PkgConfig::SDL2)
target_include_directories(gui_gamepad PRIVATE ${PROJECT_SOURCE_DIR}/tests)
microsteer_add_qtest(gui_frame_calibration SOURCES FrameCalibrationWindowTest.cpp TIMEOUT 300)
