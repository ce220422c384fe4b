# camera: the FrameSource interface and the real sources (OpenCV camera, file, image sequence, GenICam).
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_camera INTERFACE)
target_link_libraries(microsteer_camera INTERFACE microsteer_core opencv_core opencv_videoio opencv_imgcodecs opencv_imgproc PkgConfig::ARAVIS)
