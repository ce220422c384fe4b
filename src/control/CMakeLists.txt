# control: Algorithms 1 and 2, the adaptive controller, path planning. Pure functions of state: core + Eigen only.
add_library(microsteer_control STATIC
  AdaptiveController.cpp
  AxialIdentification.cpp
  CapOffsetFusion.cpp
  ControllerSettings.cpp
  GoalCheck.cpp
  HandednessCheck.cpp
  OffsetEstimator.cpp
  PaperAsCodedController.cpp
  PaperController.cpp
  PathFollower.cpp
  PathPlanner.cpp
  PathTools.cpp
  SteeringController.cpp
  VelocityEstimator.cpp
)
target_link_libraries(microsteer_control PUBLIC microsteer_core)
microsteer_public_headers(microsteer_control control)
microsteer_target_defaults(microsteer_control)
