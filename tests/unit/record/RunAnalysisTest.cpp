#include "microsteer/record/RunAnalysis.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "RecordTestSupport.h"
#include "microsteer/record/TelemetryCsv.h"

namespace microsteer::record {
namespace {

// A robot moving at 10 µm/s along y = 1 µm toward a target at (50, 0), reaching it at 4.5 s
// (within 5 µm), with the offset estimate converging.
std::filesystem::path writeRun(const std::filesystem::path& folder) {
    const auto path = folder / "run-telemetry.csv";
    std::ofstream out(path);
    out << telemetryCsvHeader(false);
    std::string line;
    for (int i = 0; i <= 60; ++i) {
        TelemetrySample s;
        s.frame_sequence = static_cast<std::uint64_t>(i);
        s.t_s = i * 0.1;
        s.track_state = RobotTrackState::Tracking;
        s.robot_id = 1;
        s.robot_um = {std::min(50.0, i * 1.0), 1.0};
        s.velocity_um_s = {i < 50 ? 10.0 : 0.0, 0.0};
        s.has_target = true;
        s.target_um = {50.0, 0.0};
        s.distance_to_goal_um = (s.target_um - s.robot_um).norm();
        s.offset_estimate_rad = 0.5 * (1.0 - std::exp(-i * 0.1));
        s.offset_confidence = std::min(1.0, i / 30.0);
        line.clear();
        appendTelemetryCsvRow(s, static_cast<std::uint64_t>(i), false, line);
        out << line;
    }
    return path;
}

TEST(RunAnalysis, ComputesTimeToTargetCrossTrackAndSpeed) {
    test::TempFolder dir("analyze");
    const auto csv = writeRun(dir.path());
    auto m = analyzeRun(csv, 5.0);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(m->rows, 61u);
    EXPECT_NEAR(m->duration_s, 6.0, 1e-9);
    ASSERT_TRUE(m->time_to_target_s);
    // distance <= 5 first at x = 45.01.. i.e. i = 46 (sqrt(4^2+1) = 4.12): t = 4.6 s.
    EXPECT_NEAR(*m->time_to_target_s, 4.6, 1e-9);
    // Straight line from (0, 1) to (50, 0): the robot stays within 1 µm of it.
    ASSERT_TRUE(m->cross_track_max_um);
    EXPECT_LE(*m->cross_track_max_um, 1.0);
    EXPECT_GT(*m->cross_track_max_um, 0.5);
    ASSERT_TRUE(m->speed_max_um_s);
    EXPECT_DOUBLE_EQ(*m->speed_max_um_s, 10.0);
    EXPECT_NEAR(m->path_length_um, 50.0, 1e-9);
    ASSERT_TRUE(m->offset_final_deg);
    EXPECT_NEAR(*m->offset_final_deg, 0.5 * (1.0 - std::exp(-6.0)) * 180.0 / M_PI, 1e-6);
}

TEST(RunAnalysis, WritesAPlotPng) {
    test::TempFolder dir("plot");
    auto m = analyzeRun(writeRun(dir.path()), 5.0);
    ASSERT_TRUE(m);
    const auto png = dir.path() / "plot.png";
    ASSERT_TRUE(plotRun(*m, png));
    const cv::Mat img = cv::imread(png.string());
    ASSERT_FALSE(img.empty());
    EXPECT_EQ(img.cols, 1000);
    // Not a blank page: the curves and axes cover a fair part of it.
    cv::Mat grey;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    EXPECT_GT(img.total() - static_cast<std::size_t>(cv::countNonZero(grey > 250)), 5000u);
}

TEST(RunAnalysis, RejectsAFileThatIsNotTelemetry) {
    test::TempFolder dir("notcsv");
    const auto path = dir.path() / "tracks.csv";
    std::ofstream(path) << "frame,particle,x,y,mass,size,ecc\n1,2,3,4,5,6,7\n";
    auto m = analyzeRun(path, 5.0);
    ASSERT_FALSE(m);
    EXPECT_NE(m.error().message.find("t_s"), std::string::npos) << m.error().message;
}

}  // namespace
}  // namespace microsteer::record
