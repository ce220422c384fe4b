#pragma once
// The vision trackers' settings, derived from the session's settings and the camera's scale:
// one place, so the loop and its tests agree on what the trackers are told.

#include "microsteer/core/ImageToLab.h"
#include "microsteer/pipeline/PipelineSettings.h"
#include "microsteer/vision/DetectorSettings.h"
#include "microsteer/vision/MultiObjectTracker.h"
#include "microsteer/vision/RobotTracker.h"

namespace microsteer::pipeline {

// tracking.detector at the camera's micrometres per pixel.
vision::DetectorSettings detectorFor(const PipelineSettings& s, const ImageToLab& image_to_lab);

// The selected robot's tracker: how long it may coast, the size of its search window.
vision::RobotTrackerSettings robotTrackerFor(const PipelineSettings& s);

// The tracker of everything in view: its search range covers three times the fastest speed
// (tracking.max_speed_um_s; with the simulated microscope the world's speed too) over one
// detection interval, and at least a robot's radius.
vision::MultiObjectTrackerSettings everythingTrackerFor(const PipelineSettings& s,
                                                        const ImageToLab& image_to_lab);

}  // namespace microsteer::pipeline
