# record: recorder thread, video writers, telemetry CSV, JSON sidecar, replay.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_record INTERFACE)
target_link_libraries(microsteer_record INTERFACE microsteer_core microsteer_camera opencv_core opencv_videoio opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
