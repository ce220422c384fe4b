# record: recorder thread, video writers and reader (FFmpeg's libraries), telemetry CSV, JSON
# sidecar, replay.
add_library(microsteer_record STATIC
  CsvFile.cpp
  CsvTable.cpp
  EventsCsv.cpp
  HersheyText.cpp
  Libav.cpp
  OverlayPainterCv.cpp
  Recorder.cpp
  RecordingSettings.cpp
  RunAnalysis.cpp
  RunPlot.cpp
  ReplaySource.cpp
  Sidecar.cpp
  Snapshot.cpp
  TelemetryCsv.cpp
  TelemetryWriter.cpp
  VideoFileReader.cpp
  VideoFileWorker.cpp
  VideoFileWriter.cpp
)
# FFmpeg's libraries write the videos (each frame with its capture time, crash-safe) and read
# them back; they stay private: no public header of record includes them.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)
target_link_libraries(microsteer_record
  PUBLIC microsteer_core microsteer_camera_interface opencv_core opencv_imgcodecs
         opencv_imgproc nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE PkgConfig::LIBAV)
microsteer_public_headers(microsteer_record record)
microsteer_target_defaults(microsteer_record)
