# vision: detection and tracking. core + OpenCV imgproc; no Qt, no threads.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_vision INTERFACE)
target_link_libraries(microsteer_vision INTERFACE microsteer_core opencv_core opencv_imgproc)
