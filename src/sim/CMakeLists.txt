# sim: the simulated world, its microscope (a FrameSource) and its coils (a CoilDriver).
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_sim INTERFACE)
target_link_libraries(microsteer_sim INTERFACE microsteer_core microsteer_camera microsteer_coils opencv_core opencv_imgproc)
