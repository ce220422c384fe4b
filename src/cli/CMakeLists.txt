# microsteer-cli: the headless runner. Uses the pipeline and never Qt. Two executables, so that
# the common batch call (`detect` on PNG/TIFF images, and every --help) starts without loading
# OpenCV's codec libraries and the devices' (docs/performance.md, "Start-up"):
#   microsteer-cli       the front end: usage, detect on PNG/TIFF; execs the full one otherwise
#   microsteer-cli-full  every command, every input format

# What both share: flags, the command list, detect itself, its image lists and the PNG/TIFF
# reader (no OpenCV codec, no device library).
add_library(microsteer_cli_common STATIC
  ArgParser.cpp
  CommandList.cpp
  DetectCommand.cpp
  FrontDetectInput.cpp
  ImageInputs.cpp
  ImageSequenceReader.cpp
  PngTiffReader.cpp
  RecordingSidecar.cpp
)
target_link_libraries(microsteer_cli_common PUBLIC microsteer_vision PNG::PNG TIFF::TIFF)
target_include_directories(microsteer_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
microsteer_target_defaults(microsteer_cli_common)

add_executable(microsteer-cli-full
  main.cpp
  AnalyzeCommand.cpp
  ListDevicesCommand.cpp
  ProgressLine.cpp
  DetectInputAnyFormat.cpp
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
target_link_libraries(microsteer-cli-full PRIVATE microsteer_cli_common microsteer_pipeline)
target_link_libraries(microsteer-cli-full PRIVATE microsteer_vision opencv_imgcodecs opencv_videoio)
target_link_libraries(microsteer-cli-full PRIVATE microsteer_coils)
target_link_libraries(microsteer-cli-full PRIVATE microsteer_record)
microsteer_target_defaults(microsteer-cli-full)

add_executable(microsteer-cli FrontMain.cpp)
target_link_libraries(microsteer-cli PRIVATE microsteer_cli_common)
microsteer_target_defaults(microsteer-cli)
# Whoever builds or runs microsteer-cli gets the executable it hands commands to.
add_dependencies(microsteer-cli microsteer-cli-full)
