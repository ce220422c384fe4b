// Accuracy of the detector and of the selected-robot tracker on frames of the simulated
// microscope, whose ground truth is exact.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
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

sim::SimulationSettings smallCamera(double noise_scale, int width = 640, int height = 512) {
    sim::SimulationSettings s;
    s.width_px = width;
    s.height_px = height;
    s.noise_scale = noise_scale;
    return s;
}

ParticleTruth beadAt(const ImageToLab& geo, PixelVec p, double heading_rad, int id) {
    ParticleTruth t;
    t.id = id;
    t.kind = id == 0 ? ParticleKind::Robot : ParticleKind::OtherSwimmer;
    t.position_um = geo.toLab(p);
    t.heading_rad = heading_rad;
    t.radius_um = 2.35;
    return t;
}

struct Accuracy {
    double rmse_px;
    int beads;
    int found;
    int false_detections;
    double cap_alignment;  // mean cos between cap_direction and the heading
};

// A grid of beads at random sub-pixel positions and headings, `frames` times.
Accuracy measure(double noise_scale, int frames) {
    const sim::SimulationSettings settings = smallCamera(noise_scale);
    const ImageToLab geo = settings.imageToLab();
    sim::BrightFieldRenderer renderer(settings);
    BlobDetector detector(DetectorSettings{});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> frac(-0.5, 0.5);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    cv::Mat image;
    std::vector<Detection> dets;
    Accuracy a{0.0, 0, 0, 0, 0.0};
    double sum2 = 0.0;
    int caps = 0;
    for (int f = 0; f < frames; ++f) {
        GroundTruth truth;
        for (int gy = 0; gy < 5; ++gy) {
            for (int gx = 0; gx < 6; ++gx) {
                const PixelVec p{50.0 + gx * 100.0 + frac(rng) * 20,
                                 50.0 + gy * 100.0 + frac(rng) * 20};
                truth.particles.push_back(beadAt(geo, p, angle(rng), 1));
            }
        }
        renderer.render(truth, image);
        EXPECT_TRUE(detector.detect(image, dets));
        std::vector<bool> used(dets.size(), false);
        for (const ParticleTruth& t : truth.particles) {
            ++a.beads;
            const PixelVec p = geo.toPixels(t.position_um);
            for (std::size_t i = 0; i < dets.size(); ++i) {
                const PixelVec e = dets[i].position_px - p;
                if (e.norm() > 2.0)
                    continue;
                used[i] = true;
                ++a.found;
                sum2 += e.squaredNorm();
                if (dets[i].cap_direction) {
                    const double h = ImageToLab::labAngleToImageAngle_rad(t.heading_rad);
                    a.cap_alignment += dets[i].cap_direction->dot(Vec2::fromAngle(h));
                    ++caps;
                }
                break;
            }
        }
        for (bool u : used)
            a.false_detections += u ? 0 : 1;
    }
    a.rmse_px = std::sqrt(sum2 / std::max(a.found, 1));
    a.cap_alignment /= std::max(caps, 1);
    std::printf("noise x%.0f: %d beads, %d found, %d false, RMSE %.4f px, cap alignment %.3f\n",
                noise_scale, a.beads, a.found, a.false_detections, a.rmse_px, a.cap_alignment);
    return a;
}

TEST(SimulatedFrames, LocalisationAndRecallAtDefaultNoise) {
    const Accuracy a = measure(1.0, 70);  // 2100 beads
    EXPECT_LE(a.rmse_px, 0.1);            // the bar at the default noise
    // Recall ≥ 99.9 %: with 2100 beads at most 2 may be missed.
    EXPECT_GE(a.found, a.beads - 2);
    EXPECT_EQ(a.false_detections, 0);
    // The cap direction follows the heading (the cap is at the back of the swimmer).
    EXPECT_GT(a.cap_alignment, 0.8);
}

TEST(SimulatedFrames, LocalisationAtThreeTimesTheNoise) {
    const Accuracy a = measure(3.0, 35);
    EXPECT_LE(a.rmse_px, 0.3);  // the bar at 3x noise
    EXPECT_GE(a.found, a.beads - 1);
    EXPECT_EQ(a.false_detections, 0);
}

TEST(SimulatedFrames, NoFalseDetectionsOnCleanBackground) {
    for (double noise : {1.0, 3.0}) {
        const sim::SimulationSettings settings = smallCamera(noise);
        sim::BrightFieldRenderer renderer(settings);
        BlobDetector detector(DetectorSettings{});
        cv::Mat image;
        std::vector<Detection> dets;
        int total = 0;
        for (int f = 0; f < 20; ++f) {
            renderer.render(GroundTruth{}, image);
            ASSERT_TRUE(detector.detect(image, dets));
            total += static_cast<int>(dets.size());
        }
        EXPECT_EQ(total, 0) << "noise x" << noise;
    }
}

// The robot drives a Lissajous path; two swimmers circle it, coming within 1.15–1.5
// diameters of it again and again. The tracker must stay on the robot for 10,000 frames.
TEST(SimulatedFrames, SelectedRobotKeepsIdentityThroughCrossings) {
    const sim::SimulationSettings settings = smallCamera(1.0, 320, 320);
    const ImageToLab geo = settings.imageToLab();
    sim::BrightFieldRenderer renderer(settings);
    const double d = 4.7 / 0.345;
    RobotTracker tracker(DetectorSettings{});
    cv::Mat image;
    const double dt = 1.0 / 30.0;
    int tracking = 0;
    int on_robot = 0;
    double min_gap_d = 1e9;
    const int frames = 10000;
    for (int f = 0; f < frames; ++f) {
        const double t = f * dt;
        const PixelVec robot{160.0 + 60.0 * std::sin(0.21 * t), 160.0 + 50.0 * std::sin(0.33 * t)};
        const double heading =
            std::atan2(-50.0 * 0.33 * std::cos(0.33 * t), 60.0 * 0.21 * std::cos(0.21 * t));
        GroundTruth truth;
        truth.particles.push_back(beadAt(geo, robot, heading, 0));
        for (int k = 0; k < 2; ++k) {
            const double m = d * (2.3 + 1.0 * std::cos((0.9 + 0.4 * k) * t + k));  // 1.3–3.3 d
            const double a = (0.7 - 1.5 * k) * t + 2.0 * k;
            const PixelVec p = robot + PixelVec{m * std::cos(a), m * std::sin(a)};
            min_gap_d = std::min(min_gap_d, m / d);
            truth.particles.push_back(beadAt(geo, p, a, k + 1));
        }
        renderer.render(truth, image);
        if (f == 0) {
            std::vector<Detection> dets;
            BlobDetector full(DetectorSettings{});
            ASSERT_TRUE(full.detect(image, dets));
            ASSERT_TRUE(tracker.select(robot, dets, 10.0));
        }
        const TrackUpdate u = tracker.update(image, t);
        if (u.status == TrackStatus::Tracking)
            ++tracking;
        if ((u.position_px - robot).norm() < 0.25 * d)
            ++on_robot;
    }
    std::printf("crossings: closest %.2f diameters, tracking %d/%d, on the robot %d/%d\n",
                min_gap_d, tracking, frames, on_robot, frames);
    EXPECT_LE(min_gap_d, 1.5);    // the scenario really brings them within 1.5 diameters
    EXPECT_EQ(on_robot, frames);  // never on a neighbour, never lost
    EXPECT_GE(tracking, frames - 10);
}

}  // namespace
}  // namespace microsteer::vision
