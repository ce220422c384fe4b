// Counts every global operator new while the tracking path runs in steady state: the loop
// thread must not allocate per frame. cv::Mat buffers come from cv::fastMalloc, not operator
// new, but every Mat allocation also creates its UMatData with operator new, so a Mat that is
// (re)allocated is counted too (CounterSeesOpenCvAllocations checks it). A dedicated
// executable, because replacing operator new affects the whole program.

#include <gtest/gtest.h>

#include "support/CountingOperatorNew.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/RobotTracker.h"

namespace microsteer::vision {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWarmUpFrames = 20;
constexpr int kCountedFrames = 200;

ParticleTruth bead(const ImageToLab& geo, PixelVec p, double heading_rad, ParticleKind kind) {
    ParticleTruth t;
    t.kind = kind;
    t.position_um = geo.toLab(p);
    t.heading_rad = heading_rad;
    t.radius_um = 2.35;
    return t;
}

// The robot on a loop that takes it to within 5 px of the left edge (the ROI is clipped there)
// with two swimmers circling it; `colour` delivers BGR frames (the channel conversion path).
long allocationsDuringRoiTracking(bool colour, int& tracking) {
    sim::SimulationSettings s;
    s.width_px = 640;
    s.height_px = 512;
    const ImageToLab geo = s.imageToLab();
    sim::BrightFieldRenderer renderer(s);
    const double d = 4.7 / 0.345;
    const auto robotAt = [](double t) {
        return PixelVec{200.0 + 195.0 * std::cos(0.8 * t), 256.0 + 150.0 * std::sin(0.8 * t)};
    };
    cv::Mat grey;
    cv::Mat bgr;
    RobotTracker tracker(DetectorSettings{});
    tracker.selectAt(robotAt(0.0));
    long during = 0;
    tracking = 0;
    for (int f = 0; f < kWarmUpFrames + kCountedFrames; ++f) {
        const double t = f / 30.0;
        const PixelVec robot = robotAt(t);
        GroundTruth truth;
        truth.particles.push_back(bead(geo, robot, 0.8 * t + kPi / 2, ParticleKind::Robot));
        for (int k = 0; k < 2; ++k) {
            const double a = (1.1 - 2.0 * k) * t + k * kPi;
            truth.particles.push_back(
                bead(geo, robot + PixelVec{2.2 * d * std::cos(a), 2.2 * d * std::sin(a)}, a,
                     ParticleKind::OtherSwimmer));
        }
        renderer.render(truth, grey);
        if (colour)
            cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
        const long before = test::allocationsSoFar();
        const TrackUpdate u = tracker.update(colour ? bgr : grey, t);
        if (f >= kWarmUpFrames) {
            during += test::allocationsSoFar() - before;
            tracking +=
                (u.status == TrackStatus::Tracking && (u.position_px - robot).norm() < 1.0) ? 1 : 0;
        }
    }
    return during;
}

TEST(NoAllocation, RoiTrackingOfTheSelectedRobot) {
    int tracking = 0;
    EXPECT_EQ(allocationsDuringRoiTracking(false, tracking), 0);
    // The path really is tracked (a tracker that returns early would allocate nothing too).
    EXPECT_EQ(tracking, kCountedFrames);
}

TEST(NoAllocation, RoiTrackingOnColourFrames) {
    int tracking = 0;
    EXPECT_EQ(allocationsDuringRoiTracking(true, tracking), 0);
    EXPECT_EQ(tracking, kCountedFrames);
}

// Full-frame detection with both refinements, cycling through a few frames once each has been
// seen (the detections vector keeps the capacity of the most crowded one).
long allocationsDuringFullFrameDetection(Refinement refinement, std::size_t& detections,
                                         int threads = 1) {
    sim::SimulationSettings s;
    s.width_px = 640;
    s.height_px = threads == 2 ? 1100 : 512;  // two bands need 2 × 256 map rows
    const ImageToLab geo = s.imageToLab();
    sim::BrightFieldRenderer renderer(s);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(20.0, 620.0);
    std::uniform_real_distribution<double> y(20.0, s.height_px - 20.0);
    std::vector<cv::Mat> frames(5);
    for (cv::Mat& m : frames) {
        GroundTruth truth;
        for (int i = 0; i < 30; ++i)
            truth.particles.push_back(bead(geo, {x(rng), y(rng)}, 0.0, ParticleKind::PassiveBead));
        renderer.render(truth, m);
    }
    DetectorSettings settings;
    settings.refinement = refinement;
    BlobDetector detector(settings);
    detector.setThreads(threads);
    std::vector<Detection> dets;
    for (const cv::Mat& m : frames)
        EXPECT_TRUE(detector.detect(m, dets));
    EXPECT_EQ(detector.lastBands(), threads);
    long during = 0;
    detections = 0;
    for (int k = 0; k < kCountedFrames; ++k) {
        const cv::Mat& m = frames[static_cast<std::size_t>(k) % frames.size()];
        const long before = test::allocationsSoFar();
        const bool ok = static_cast<bool>(detector.detect(m, dets));
        during += test::allocationsSoFar() - before;
        EXPECT_TRUE(ok);
        detections += dets.size();
    }
    return during;
}

TEST(NoAllocation, FullFrameDetectionRadialSymmetry) {
    std::size_t detections = 0;
    EXPECT_EQ(allocationsDuringFullFrameDetection(Refinement::RadialSymmetry, detections), 0);
    // Most of the 30 random beads per frame are found (a few overlap or touch the border).
    EXPECT_GT(detections, static_cast<std::size_t>(kCountedFrames) * 20);
}

TEST(NoAllocation, FullFrameDetectionTwoBands) {
    // The worker thread is started by the first frame; the hand-overs allocate nothing.
    std::size_t detections = 0;
    EXPECT_EQ(allocationsDuringFullFrameDetection(Refinement::RadialSymmetry, detections, 2), 0);
    EXPECT_GT(detections, static_cast<std::size_t>(kCountedFrames) * 20);
}

TEST(NoAllocation, FullFrameDetectionMaskedCentroid) {
    std::size_t detections = 0;
    EXPECT_EQ(allocationsDuringFullFrameDetection(Refinement::MaskedCentroid, detections), 0);
    EXPECT_GT(detections, static_cast<std::size_t>(kCountedFrames) * 20);
}

TEST(NoAllocation, CounterSeesOpenCvAllocations) {
    // Guards the guard: the counter must notice a real allocation, a Mat's included.
    long before = test::allocationsSoFar();
    auto v = std::make_unique<std::vector<int>>(100);
    EXPECT_GT(test::allocationsSoFar(), before);
    EXPECT_EQ(v->size(), 100u);
    before = test::allocationsSoFar();
    cv::Mat m(64, 64, CV_8UC1);
    EXPECT_GT(test::allocationsSoFar(), before);
    EXPECT_EQ(m.total(), 64u * 64u);
}

}  // namespace
}  // namespace microsteer::vision
