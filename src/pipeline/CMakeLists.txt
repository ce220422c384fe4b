# pipeline: the capture and loop threads, configuration, device selection.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_pipeline INTERFACE)
target_link_libraries(microsteer_pipeline INTERFACE microsteer_core microsteer_vision microsteer_control microsteer_coils microsteer_camera microsteer_sim microsteer_record nlohmann_json::nlohmann_json Threads::Threads)
