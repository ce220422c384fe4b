# camera: the FrameSource implementations for real inputs (OpenCV camera, video file, image
# sequence, GenICam through Aravis) and openCameraSource(), which picks one from a spec string.
add_library(microsteer_camera STATIC
  LatestFrameSlot.cpp
  FrameIdUnwrapper.cpp
  HardwareClockMapper.cpp
  VideoFileSource.cpp
  ImageSequencePattern.cpp
  ImageSequenceSource.cpp
  OpenCvCameraSource.cpp
  GenicamPixelFormat.cpp
  GenicamSource.cpp
  ListGenicamCameras.cpp
  ListVideoDevices.cpp
  OpenCameraSource.cpp
)
target_link_libraries(microsteer_camera PUBLIC microsteer_core opencv_core opencv_videoio opencv_imgcodecs opencv_imgproc PkgConfig::ARAVIS Threads::Threads)
microsteer_target_defaults(microsteer_camera)
