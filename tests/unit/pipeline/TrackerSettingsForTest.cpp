// The trackers' settings come from tracking settings and the camera's scale; the simulator's
// settings count only when the simulator is the source (issue 14: a simulation setting never
// drives a real device).

#include <gtest/gtest.h>

#include "microsteer/pipeline/TrackerSettingsFor.h"

namespace microsteer::pipeline {
namespace {

constexpr double kUmPerPx = 0.5;

double searchRange_um(const PipelineSettings& s) {
    return everythingTrackerFor(s, ImageToLab(kUmPerPx, 1024)).search_range_px * kUmPerPx;
}

TEST(TrackerSettingsFor, ACameraIgnoresTheSimulatedWorldsSpeed) {
    PipelineSettings s;
    s.source.spec = "opencv:0";
    s.tracking.full_detection_interval_s = 0.1;
    s.simulation.speed_um_s = 8.0;
    const double with_slow_world = searchRange_um(s);
    s.simulation.speed_um_s = 80.0;
    EXPECT_DOUBLE_EQ(searchRange_um(s), with_slow_world);
    // 3 x 8 um/s (tracking.max_speed_um_s's default) x 0.1 s.
    EXPECT_NEAR(with_slow_world, 2.4, 1e-9);
}

TEST(TrackerSettingsFor, ACameraFollowsTheTrackingSpeedSetting) {
    PipelineSettings s;
    s.source.spec = "file:run.avi";
    s.tracking.full_detection_interval_s = 0.1;
    s.control.robot_radius_um = 1.0;
    s.tracking.max_speed_um_s = 40.0;
    EXPECT_NEAR(searchRange_um(s), 3.0 * 40.0 * 0.1, 1e-9);
}

TEST(TrackerSettingsFor, TheSimulatorsOwnSourceCountsItsWorldsSpeedWhenFaster) {
    PipelineSettings s;
    s.source.spec = "sim";
    s.tracking.full_detection_interval_s = 0.1;
    s.control.robot_radius_um = 1.0;
    s.simulation.speed_um_s = 80.0;
    EXPECT_NEAR(searchRange_um(s), 3.0 * 80.0 * 0.1, 1e-9);
    s.simulation.speed_um_s = 2.0;  // slower than the tracking setting: the setting holds
    EXPECT_NEAR(searchRange_um(s), 3.0 * 8.0 * 0.1, 1e-9);
}

TEST(TrackerSettingsFor, TheRangeIsNeverBelowTheRobotsRadius) {
    PipelineSettings s;
    s.source.spec = "opencv:0";
    s.tracking.full_detection_interval_s = 0.0;  // every frame: 1/30 s counts
    s.tracking.max_speed_um_s = 1.0;
    s.control.robot_radius_um = 2.35;
    EXPECT_NEAR(searchRange_um(s), 2.35, 1e-9);
}

}  // namespace
}  // namespace microsteer::pipeline
