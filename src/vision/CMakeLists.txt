# vision: detection and tracking. core + OpenCV imgproc; no Qt. One thread of its own: the
# detector's second row band (detector/BandWorker), only when asked for.
# BlobDetector composes the stages in detector/ (one file each, docs/tracking.md).
add_library(microsteer_vision STATIC
  BlobDetector.cpp
  SettingsEstimator.cpp
  detector/BackgroundEstimator.cpp
  detector/BandPass.cpp
  detector/CapEstimator.cpp
  detector/BandWorker.cpp
  detector/ChannelSelector.cpp
  detector/ConnectedRegion.cpp
  detector/DetectorGeometry.cpp
  detector/DuplicateMerger.cpp
  detector/MaskedCentroidRefiner.cpp
  detector/PeakFinder.cpp
  detector/RadialSymmetryRefiner.cpp
  detector/SmoothedSignal.cpp
  MultiObjectTracker.cpp
  RobotTracker.cpp
  TrackUpdate.cpp
)
target_link_libraries(microsteer_vision PUBLIC microsteer_core opencv_core opencv_imgproc)
microsteer_public_headers(microsteer_vision vision)
microsteer_target_defaults(microsteer_vision)
