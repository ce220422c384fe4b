# pipeline: the capture and loop threads, the lockstep runner, configuration, device
# selection and the trial harness. All of the core parts + std::thread; never Qt.
add_library(microsteer_pipeline STATIC
  AnnotatedSnapshot.cpp
  ClosedLoop.cpp
  Devices.cpp
  FieldCommanderFactory.cpp
  FieldModePlayer.cpp
  FieldModeSettings.cpp
  FieldScript.cpp
  FrameWatchdog.cpp
  LockstepRunner.cpp
  LoopCore.cpp
  LoopEvents.cpp
  LoopCoreCameraFrame.cpp
  FrameCalibration.cpp
  OverlayBuilder.cpp
  PacedFrameSource.cpp
  PathFile.cpp
  SessionTiming.cpp
  SettingsJson.cpp
  SettingsRanges.cpp
  SnapshotRecorder.cpp
  StartupTracking.cpp
  TrackerSettingsFor.cpp
  TrialHarness.cpp
)
target_link_libraries(microsteer_pipeline PUBLIC
  microsteer_core microsteer_vision microsteer_control microsteer_coils microsteer_camera
  microsteer_sim microsteer_record nlohmann_json::nlohmann_json Threads::Threads)
microsteer_public_headers(microsteer_pipeline pipeline)
microsteer_target_defaults(microsteer_pipeline)
