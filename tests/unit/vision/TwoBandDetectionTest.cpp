// The two-band path (BlobDetector::setThreads(2): the frame's map rows in two row bands, the
// second searched on a worker thread) gives exactly what one band gives: every field of every
// detection bit for bit, in the same order, and the same candidate count, on frames crowded
// with beads and with beads straddling the line between the bands, for every integer format,
// radial annuli and Auto polarity, repeatedly on one detector (its buffers and its worker are
// reused).

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/BlobDetector.h"

namespace microsteer::vision {
namespace {

// Beads at random places, and a row of touching beads across the middle rows (where the two
// bands meet: map row rows/2/factor).
cv::Mat crowdedLargeFrame(unsigned seed) {
    sim::SimulationSettings s;
    s.width_px = 1024;
    s.height_px = 1200;
    const ImageToLab geo = s.imageToLab();
    sim::BrightFieldRenderer renderer(s);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(5.0, 1019.0);
    std::uniform_real_distribution<double> y(5.0, 1195.0);
    std::uniform_real_distribution<double> jitter(-6.0, 6.0);
    GroundTruth truth;
    const auto add = [&](PixelVec p, ParticleKind kind) {
        ParticleTruth t;
        t.id = static_cast<int>(truth.particles.size()) + 1;
        t.kind = kind;
        t.position_um = geo.toLab(p);
        t.heading_rad = 0.3 * t.id;
        t.radius_um = 2.35;
        truth.particles.push_back(t);
    };
    for (int i = 0; i < 250; ++i)
        add({x(rng), y(rng)}, ParticleKind::PassiveBead);
    for (double bx = 10.0; bx < 1014.0; bx += 12.0)
        add({bx, 600.0 + jitter(rng)}, ParticleKind::OtherSwimmer);
    add({512.3, 599.6}, ParticleKind::Robot);
    cv::Mat image;
    renderer.render(truth, image);
    return image;
}

std::vector<std::uint64_t> bits(const std::vector<Detection>& dets) {
    std::vector<std::uint64_t> v;
    for (const Detection& d : dets) {
        for (double f :
             {d.position_px.x, d.position_px.y, d.area_px, d.mass, d.size_px, d.eccentricity})
            v.push_back(std::bit_cast<std::uint64_t>(f));
        v.push_back(d.cap_direction.has_value());
        if (d.cap_direction) {
            v.push_back(std::bit_cast<std::uint64_t>(d.cap_direction->x));
            v.push_back(std::bit_cast<std::uint64_t>(d.cap_direction->y));
        }
    }
    return v;
}

void expectSameAsOneBand(const DetectorSettings& settings, const std::vector<cv::Mat>& frames,
                         const char* name) {
    BlobDetector one(settings);
    BlobDetector two(settings);
    two.setThreads(2);
    std::vector<Detection> a;
    std::vector<Detection> b;
    for (int round = 0; round < 2; ++round) {
        for (std::size_t i = 0; i < frames.size(); ++i) {
            ASSERT_TRUE(one.detect(frames[i], a)) << name;
            ASSERT_TRUE(two.detect(frames[i], b)) << name;
            EXPECT_EQ(one.lastBands(), 1) << name;
            EXPECT_EQ(two.lastBands(), 2) << name;
            EXPECT_GT(a.size(), 200u) << name << " frame " << i;
            EXPECT_EQ(a.size(), b.size()) << name << " frame " << i;
            EXPECT_EQ(bits(a), bits(b)) << name << " frame " << i;
            EXPECT_EQ(one.lastCandidateCount(), two.lastCandidateCount()) << name;
            EXPECT_EQ(one.lastThreshold(), two.lastThreshold()) << name;
        }
    }
}

TEST(TwoBandDetection, SameDetectionsAsOneBandOnEveryIntegerFormat) {
    std::vector<cv::Mat> grey;
    for (unsigned seed : {1u, 2u, 3u})
        grey.push_back(crowdedLargeFrame(seed));
    std::vector<cv::Mat> grey16;
    std::vector<cv::Mat> bgr;
    for (const cv::Mat& g : grey) {
        cv::Mat m16;
        g.convertTo(m16, CV_16U, 16.0, 300.0);  // 12-bit data, offset
        grey16.push_back(m16);
        cv::Mat c;
        cv::cvtColor(g, c, cv::COLOR_GRAY2BGR);
        bgr.push_back(c);
    }
    expectSameAsOneBand(DetectorSettings{}, grey, "8-bit");
    expectSameAsOneBand(DetectorSettings{}, grey16, "16-bit");
    expectSameAsOneBand(DetectorSettings{}, bgr, "BGR");
    DetectorSettings ring;
    ring.radial_inner_fraction = 0.3;
    ring.radial_outer_fraction = 0.6;
    ring.polarity = Polarity::Auto;
    ring.min_separation_px = 20.0;  // a wider peak window, so a wider overlap
    expectSameAsOneBand(ring, grey, "annulus, auto, separation 20");
}

TEST(TwoBandDetection, SmallFramesFloatFramesAndTheBandPassStayOneBand) {
    BlobDetector detector(DetectorSettings{});
    detector.setThreads(2);
    std::vector<Detection> dets;
    const cv::Mat large = crowdedLargeFrame(4);
    ASSERT_TRUE(detector.detectInRegion(large, cv::Rect(400, 500, 120, 120), dets));
    EXPECT_EQ(detector.lastBands(), 1);  // an ROI: far fewer map rows than two bands need
    cv::Mat f32;
    large.convertTo(f32, CV_32F, 1.0 / 255.0);
    ASSERT_TRUE(detector.detect(f32, dets));
    EXPECT_EQ(detector.lastBands(), 1);
    DetectorSettings centroid;
    centroid.refinement = Refinement::MaskedCentroid;
    BlobDetector band_pass(centroid);
    band_pass.setThreads(2);
    ASSERT_TRUE(band_pass.detect(large, dets));
    EXPECT_EQ(band_pass.lastBands(), 1);
    ASSERT_TRUE(detector.detect(large, dets));
    EXPECT_EQ(detector.lastBands(), 2);
}

}  // namespace
}  // namespace microsteer::vision
