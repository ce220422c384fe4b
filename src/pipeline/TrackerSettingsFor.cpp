#include "microsteer/pipeline/TrackerSettingsFor.h"

#include <algorithm>

namespace microsteer::pipeline {

vision::DetectorSettings detectorFor(const PipelineSettings& s, const ImageToLab& image_to_lab) {
    vision::DetectorSettings d = s.tracking.detector;
    d.um_per_px = image_to_lab.umPerPx();
    return d;
}

vision::RobotTrackerSettings robotTrackerFor(const PipelineSettings& s) {
    vision::RobotTrackerSettings r;
    r.max_coast_s = s.tracking.max_coast_s;
    if (s.tracking.roi_size_um && s.tracking.detector.diameter_um > 0.0)
        r.roi_half_diameters = *s.tracking.roi_size_um / (2.0 * s.tracking.detector.diameter_um);
    return r;
}

vision::MultiObjectTrackerSettings everythingTrackerFor(const PipelineSettings& s,
                                                        const ImageToLab& image_to_lab) {
    vision::MultiObjectTrackerSettings m;
    // A swimmer at 3x the fastest speed moves this far between two detection passes. The
    // simulated world's speed is known for its own source only: a camera's sample is not the
    // simulator's (issue 14: simulation settings never drive real devices).
    const bool simulated_source = s.source.spec == "sim";
    const double fastest_um_s = simulated_source
                                    ? std::max(s.tracking.max_speed_um_s, s.simulation.speed_um_s)
                                    : s.tracking.max_speed_um_s;
    const double max_step_um =
        3.0 * fastest_um_s * std::max(s.tracking.full_detection_interval_s, 1.0 / 30.0);
    m.search_range_px = image_to_lab.toPixels(std::max(max_step_um, s.control.robot_radius_um));
    m.memory_frames = 3;
    return m;
}

}  // namespace microsteer::pipeline
