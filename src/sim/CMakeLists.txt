# sim: the simulated world, its microscope (a FrameSource) and its coils (a CoilDriver).
add_library(microsteer_sim STATIC
  SimulationSettings.cpp
  CameraMount.cpp
  World.cpp
  MagneticRoller.cpp
  MagneticModel.cpp
  NearWall.cpp
  BeadProfile.cpp
  StaticScene.cpp
  CameraResponse.cpp
  BrightFieldRenderer.cpp
  SimulatedMicroscope.cpp
  SimulatedCoils.cpp
  SimulatedRig.cpp
  WorldPreset.cpp
  RealismMetrics.cpp
)
target_link_libraries(microsteer_sim PUBLIC microsteer_core microsteer_camera_interface
  microsteer_coils_interface opencv_core opencv_imgproc)
microsteer_public_headers(microsteer_sim sim)
microsteer_target_defaults(microsteer_sim)
# The noise pass takes one square root per pixel; without errno semantics GCC vectorises it.
set_source_files_properties(BrightFieldRenderer.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
