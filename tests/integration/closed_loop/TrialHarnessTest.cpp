// A small, seeded version of the trial harness. The 100-trial figures in
// docs/performance.md come from `microsteer-cli trials`, not from here.

#include "microsteer/pipeline/TrialHarness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace microsteer::pipeline {
namespace {

TEST(TrialHarness, AdaptiveReachesTargetsWithinThreeTimesTheStraightLineTime) {
    TrialConfig config;
    config.task = TrialTask::Target;
    config.mode = control::ControllerMode::Adaptive;
    config.seed = 100;
    config.hold_s = 4.0;
    std::vector<TrialResult> results;
    std::vector<double> latencies;
    for (int i = 0; i < 3; ++i)
        results.push_back(runTrial(config, i, latencies));
    const TrialSummary s = summarize(config, results, latencies);
    for (const TrialResult& r : results)
        EXPECT_TRUE(r.success) << "trial " << r.index << ": " << r.failure;
    EXPECT_EQ(s.success_rate, 1.0);
    ASSERT_TRUE(s.time_ratio_median);
    // The target for 100 trials is a median of 1.2x; three trials get some slack.
    EXPECT_LE(*s.time_ratio_median, 1.5);
    ASSERT_TRUE(s.hold_radius_um_median);
    EXPECT_LE(*s.hold_radius_um_median, 8.0);
    EXPECT_GT(latencies.size(), 100u);
}

TEST(TrialHarness, AdaptiveReachesTargetsWithAnInducedMoment) {
    // Two stable headings and a field reversal that does not reverse the robot: the
    // controller learns the offset modulo 180 deg (control.axial_offset) at 2 mT.
    TrialConfig config;
    config.task = TrialTask::Target;
    config.mode = control::ControllerMode::Adaptive;
    config.magnetic_model = sim::MagneticModelKind::Induced;
    config.seed = 100;
    config.hold_s = 2.0;
    EXPECT_EQ(trialFieldMagnitude_mT(config), 2.0);
    std::vector<double> latencies;
    for (int i = 0; i < 2; ++i) {
        const TrialResult r = runTrial(config, i, latencies);
        EXPECT_TRUE(r.success) << "trial " << i << ": " << r.failure;
        // Modulo 180 deg, the estimate is the offset.
        const double error_deg =
            std::remainder(r.final_offset_estimate_deg - r.true_offset_deg, 180.0);
        EXPECT_LT(std::abs(error_deg), 15.0) << "trial " << i;
    }
}

TEST(TrialHarness, AdaptiveFollowsAnSCurveWithAnInducedMoment) {
    // Seeds whose robots, before the axial identification, left the start the wrong way and
    // turned back late (path RMS 9.6 and 16.3 um) or missed by 4.0 um: the offset estimate ran
    // away while the field led the turning robot, and the turn's side flipped on noise with
    // the path straight behind. docs/control.md, "Induced moments".
    TrialConfig config;
    config.task = TrialTask::Path;
    config.mode = control::ControllerMode::Adaptive;
    config.magnetic_model = sim::MagneticModelKind::Induced;
    std::vector<double> latencies;
    for (const std::uint64_t seed : {4u, 6u, 9u}) {
        config.seed = seed;
        const TrialResult r = runTrial(config, 0, latencies);
        EXPECT_TRUE(r.success) << "seed " << seed << ": " << r.failure;
        EXPECT_GT(r.path_samples, 0);
        EXPECT_LE(r.path_rms_um, 4.0) << "seed " << seed;
    }
}

// The realistic picture (docs/simulation.md): the tracker still follows the robot and the
// adaptive controller still arrives. The 100-trial figures are in docs/performance.md.
TEST(TrialHarness, AdaptiveReachesTargetsInTheRealisticWorld) {
    TrialConfig config;
    config.task = TrialTask::Target;
    config.world = sim::WorldPreset::Realistic;
    config.seed = 100;
    config.hold_s = 4.0;
    std::vector<TrialResult> results;
    std::vector<double> latencies;
    for (int i = 0; i < 3; ++i)
        results.push_back(runTrial(config, i, latencies));
    const TrialSummary s = summarize(config, results, latencies);
    for (const TrialResult& r : results)
        EXPECT_TRUE(r.success) << "trial " << r.index << ": " << r.failure;
    ASSERT_TRUE(s.time_ratio_median);
    EXPECT_LE(*s.time_ratio_median, 1.5);
    ASSERT_TRUE(s.hold_radius_um_median);
    EXPECT_LE(*s.hold_radius_um_median, 8.0);
}

TEST(TrialHarness, AdaptiveFollowsAnSCurveCloserThanThePaperMode) {
    TrialConfig config;
    config.task = TrialTask::Path;
    config.seed = 200;
    std::vector<double> latencies;
    config.mode = control::ControllerMode::Adaptive;
    const TrialResult adaptive = runTrial(config, 0, latencies);
    config.mode = control::ControllerMode::Paper;
    const TrialResult paper = runTrial(config, 0, latencies);
    EXPECT_TRUE(adaptive.success) << adaptive.failure;
    EXPECT_GT(adaptive.path_samples, 0);
    EXPECT_LE(adaptive.path_rms_um, 3.0);
    EXPECT_LT(adaptive.path_rms_um, paper.path_rms_um);
}

TEST(TrialHarness, ClosedLoopRollingReachesTargetsAndLearnsTheTurnedCoilAxes) {
    TrialConfig config;
    config.task = TrialTask::Target;
    config.rolling = true;
    config.seed = 300;
    config.distance_um = 40.0;
    config.hold_s = 3.0;
    std::vector<TrialResult> results;
    std::vector<double> latencies;
    for (int i = 0; i < 2; ++i)
        results.push_back(runTrial(config, i, latencies));
    for (const TrialResult& r : results) {
        EXPECT_TRUE(r.success) << "trial " << r.index << ": " << r.failure;
        EXPECT_LE(r.time_ratio, 2.0);
        // The offset it steered with is the coils' rotation against the camera.
        EXPECT_NEAR(std::remainder(r.final_offset_estimate_deg - r.true_offset_deg, 360.0), 0.0,
                    25.0);
    }
    // The bead has no fuel: the straight-line time is at the rolling speed (2.2 um/s at 1.5 Hz).
    EXPECT_NEAR(results[0].straight_line_s, 40.0 / rollingSpeed_um_s(config), 1e-9);
}

TEST(TrialHarness, DistanceToPolylineMeasuresTheCrossTrackError) {
    const std::vector<LabVec_um> line{{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}};
    EXPECT_NEAR(distanceToPolyline_um({5.0, 3.0}, line), 3.0, 1e-12);
    EXPECT_NEAR(distanceToPolyline_um({12.0, 5.0}, line), 2.0, 1e-12);
    EXPECT_NEAR(distanceToPolyline_um({-3.0, -4.0}, line), 5.0, 1e-12);
}

}  // namespace
}  // namespace microsteer::pipeline
