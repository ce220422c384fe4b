# core: value types shared by every part. STL and Eigen only: no Qt, no OpenCV, no I/O (the one
# OS call is a thread asking for real-time scheduling, ThreadPriority).
add_library(microsteer_core STATIC
  CurrentEncoding.cpp
  DeviceEvent.cpp
  DeviceEventLog.cpp
  OverlayScene.cpp
  Result.cpp
  RotatingField.cpp
  Telemetry.cpp
  ThreadPriority.cpp
)
microsteer_public_headers(microsteer_core core)
target_include_directories(microsteer_core PUBLIC ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(microsteer_core PUBLIC Eigen3::Eigen Threads::Threads)
microsteer_target_defaults(microsteer_core)
