# The interface every frame source implements and every consumer reads (Frame, FrameSource)
# and the one frame hand-over (LatestFrameSlot): headers only, so the simulator, the recorder
# and tests need neither Aravis nor videoio.
add_library(microsteer_camera_interface INTERFACE)
microsteer_public_headers(microsteer_camera_interface camera_interface)
target_link_libraries(microsteer_camera_interface INTERFACE microsteer_core opencv_core Threads::Threads)

# camera: the FrameSource implementations for real inputs (OpenCV camera, video file, image
# sequence, GenICam through Aravis) and openCameraSource(), which picks one from a spec string.
add_library(microsteer_camera STATIC
  FrameIdUnwrapper.cpp
  HardwareClockMapper.cpp
  VideoFileSource.cpp
  FileReadWithDeadline.cpp
  ImageSequencePattern.cpp
  ImageSequenceSource.cpp
  PushFrameTarget.cpp
  OpenCvCameraSource.cpp
  GenicamPixelFormat.cpp
  GenicamSource.cpp
  ListGenicamCameras.cpp
  ListVideoDevices.cpp
  OpenCameraSource.cpp
)
target_link_libraries(microsteer_camera PUBLIC microsteer_core microsteer_camera_interface opencv_core opencv_videoio opencv_imgcodecs opencv_imgproc PkgConfig::ARAVIS Threads::Threads)
microsteer_public_headers(microsteer_camera camera)
microsteer_target_defaults(microsteer_camera)
