# The Qt Widgets desktop app. The only place (with tests/gui) that links Qt.
# Svg: a plot exports as SVG (QSvgGenerator), Debian's qt6-svg-dev (scripts/deps.sh).
find_package(Qt6 REQUIRED COMPONENTS Widgets Svg)
qt_standard_project_setup()

# The widgets as a library, so tests/gui drives the very same window the app shows.
add_library(microsteer_ui STATIC
  AppOptions.cpp
  AppOptions.h
  AppSession.cpp
  AppSession.h
  AxisTicks.cpp
  AxisTicks.h
  ClosedLoopPort.cpp
  ClosedLoopPort.h
  CoilBackendChoice.cpp
  CoilBackendChoice.h
  CoilsPanel.cpp
  CompassWidget.cpp
  CompassWidget.h
  CoilsPanel.h
  ControlPanel.cpp
  ControlPanel.h
  CurrentBars.cpp
  CurrentBars.h
  EventLogView.cpp
  EventLogView.h
  FieldModeBox.cpp
  FieldModeBox.h
  FrameImage.cpp
  FrameImage.h
  GamepadControl.cpp
  GamepadControl.h
  LoopPort.h
  LoopStatus.cpp
  LoopStatus.h
  MainWindow.cpp
  MainWindow.h
  OverlayPainterQt.cpp
  OverlayPainterQt.h
  PlotsPanel.cpp
  PlotsPanel.h
  PlotWidget.cpp
  PlotWidget.h
  PortState.h
  RecordControl.cpp
  RecordControl.h
  FrameCalibrationControl.cpp
  FrameCalibrationControl.h
  RecordingTap.cpp
  RecordingTap.h
  RobotDescription.cpp
  RobotDescription.h
  LastSession.cpp
  LastSession.h
  SessionFile.cpp
  SessionFile.h
  SnapshotScene.cpp
  SnapshotScene.h
  SourceChoice.cpp
  SourceChoice.h
  SourcePanel.cpp
  SourcePanel.h
  TerminationSignals.cpp
  TerminationSignals.h
  Theme.cpp
  Theme.h
  TrackingPanel.cpp
  TrackingPanel.h
  VideoView.cpp
  VideoView.h
  ViewTransform.cpp
  ViewTransform.h
)
set_target_properties(microsteer_ui PROPERTIES AUTOMOC ON)
target_include_directories(microsteer_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(microsteer_ui PUBLIC microsteer_pipeline microsteer_input Qt6::Widgets Qt6::Svg)
microsteer_target_defaults(microsteer_ui)

add_executable(microsteer main.cpp)
target_link_libraries(microsteer PRIVATE microsteer_ui)
microsteer_target_defaults(microsteer)
