# microsteer-cli: headless runner. Uses the pipeline and never Qt.
add_executable(microsteer-cli
  main.cpp
  AnalyzeCommand.cpp
  ListDevicesCommand.cpp
  ArgParser.cpp
  ProgressLine.cpp
  DetectCommand.cpp
  EventPrinter.cpp
  FaultReport.cpp
  FieldModeOptions.cpp
  FrameReader.cpp
  RecordingInput.cpp
  RunCommand.cpp
  SessionOptions.cpp
  SettingsTableCommand.cpp
  RealismCommand.cpp
  TrialsCommand.cpp
  CalibrateCoilsCommand.cpp
  CalibrateFrameCommand.cpp
)
target_link_libraries(microsteer-cli PRIVATE microsteer_pipeline)
target_link_libraries(microsteer-cli PRIVATE microsteer_vision opencv_imgcodecs opencv_videoio)
target_link_libraries(microsteer-cli PRIVATE microsteer_coils)
target_link_libraries(microsteer-cli PRIVATE microsteer_record)
microsteer_target_defaults(microsteer-cli)
