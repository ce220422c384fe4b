# control: Algorithms 1 and 2, the adaptive controller, path planning. Pure functions of state: core + Eigen only.
# Placeholder until the first source file lands: then make it STATIC and list the sources.
add_library(microsteer_control INTERFACE)
target_link_libraries(microsteer_control INTERFACE microsteer_core)
