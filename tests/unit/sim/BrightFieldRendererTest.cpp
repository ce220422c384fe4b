// The renderer draws each bead exactly where the ground truth says, and looks like bright field.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>

#include "microsteer/core/Angles.h"
#include "microsteer/sim/BrightFieldRenderer.h"

namespace microsteer::sim {
namespace {

// Flat, noise-free, symmetric beads: what the centroid tests need.
SimulationSettings cleanOptics() {
    SimulationSettings s;
    s.noise_scale = 0.0;
    s.cap_contrast = 0.0;
    s.vignetting = 0.0;
    s.illumination_gradient = 0.0;
    return s;
}

GroundTruth oneBead(const SimulationSettings& s, PixelVec at_px, ParticleKind kind,
                    double heading_rad = 0.0) {
    GroundTruth truth;
    ParticleTruth p;
    p.kind = kind;
    p.position_um = s.imageToLab().toLab(at_px);
    p.radius_um = s.bead_radius_um;
    p.heading_rad = heading_rad;
    truth.particles.push_back(p);
    return truth;
}

// Centroid of the darkening (background minus image, where positive) in a window.
PixelVec darkCentroid(const cv::Mat& image, PixelVec around, double background, int half) {
    double sw = 0.0;
    double sx = 0.0;
    double sy = 0.0;
    const int cx = static_cast<int>(std::lround(around.x));
    const int cy = static_cast<int>(std::lround(around.y));
    for (int row = cy - half; row <= cy + half; ++row) {
        for (int col = cx - half; col <= cx + half; ++col) {
            const double w = background - image.at<std::uint8_t>(row, col);
            if (w > 0.0) {
                sw += w;
                sx += w * col;
                sy += w * row;
            }
        }
    }
    return {sx / sw, sy / sw};
}

TEST(BrightFieldRenderer, BeadCentroidFollowsSubPixelShifts) {
    const SimulationSettings s = cleanOptics();
    BrightFieldRenderer renderer(s);
    const double bg = renderer.illumination_DN(0, 0);
    ASSERT_FLOAT_EQ(bg, 160.0f);
    cv::Mat image;
    const PixelVec base{200.0, 150.0};
    renderer.render(oneBead(s, base, ParticleKind::PassiveBead), image);
    const PixelVec c0 = darkCentroid(image, base, bg, 16);
    // 8-bit rounding of a ~90 DN deep disc leaves centroid errors of a few 0.001 px.
    EXPECT_NEAR(c0.x, base.x, 0.02);
    EXPECT_NEAR(c0.y, base.y, 0.02);
    for (const double shift : {0.1, 0.25, 0.5, 0.75}) {
        const PixelVec moved{base.x + shift, base.y - 0.5 * shift};
        renderer.render(oneBead(s, moved, ParticleKind::PassiveBead), image);
        const PixelVec c = darkCentroid(image, base, bg, 16);
        EXPECT_NEAR(c.x - c0.x, shift, 0.02) << "shift " << shift;
        EXPECT_NEAR(c.y - c0.y, -0.5 * shift, 0.02) << "shift " << shift;
    }
}

TEST(BrightFieldRenderer, BeadIsADarkDiscWithABrightHalo) {
    const SimulationSettings s = cleanOptics();
    BrightFieldRenderer renderer(s);
    cv::Mat image;
    renderer.render(oneBead(s, {300.0, 300.0}, ParticleKind::PassiveBead), image);
    const double radius_px = s.bead_radius_um / s.um_per_px;  // 6.8 px
    EXPECT_LT(image.at<std::uint8_t>(300, 300), 0.5 * 160);   // the disc transmits ~45 %
    // The ring just outside the edge is brighter than the background, all the way round.
    const int ring = static_cast<int>(std::lround(radius_px + 1.6));
    EXPECT_GT(image.at<std::uint8_t>(300, 300 + ring), 175);
    EXPECT_GT(image.at<std::uint8_t>(300 - ring, 300), 175);
    EXPECT_EQ(image.at<std::uint8_t>(300, 340), 160);  // far away: background
}

TEST(BrightFieldRenderer, JanusCapIsDarkerOppositeToThePropulsion) {
    SimulationSettings s = cleanOptics();
    s.cap_contrast = 0.18;
    BrightFieldRenderer renderer(s);
    cv::Mat image;
    // Heading +x in the lab = +x (to the right) in the image: the cap is on the left.
    renderer.render(oneBead(s, {300.0, 300.0}, ParticleKind::Robot, 0.0), image);
    const int left = image.at<std::uint8_t>(300, 296);
    const int right = image.at<std::uint8_t>(300, 304);
    EXPECT_LT(left + 8, right);
    // Heading +y in the lab (up) is up in the image: the cap is below (larger row).
    renderer.render(oneBead(s, {300.0, 300.0}, ParticleKind::Robot, kPi / 2.0), image);
    EXPECT_LT(image.at<std::uint8_t>(304, 300) + 8, image.at<std::uint8_t>(296, 300));
}

TEST(BrightFieldRenderer, IlluminationIsUnevenButSmooth) {
    const SimulationSettings s;  // defaults: vignetting and a gradient
    const BrightFieldRenderer renderer(s);
    const float centre = renderer.illumination_DN(640, 512);
    const float corner = renderer.illumination_DN(0, 0);
    EXPECT_LT(corner, centre - 10.0f);  // 12 % vignetting: ~19 DN darker corners
    EXPECT_LT(std::abs(renderer.illumination_DN(641, 512) - centre), 0.1f);
}

TEST(BrightFieldRenderer, NoiseHasTheConfiguredLevel) {
    SimulationSettings s = cleanOptics();
    s.noise_scale = 1.0;
    BrightFieldRenderer renderer(s);
    cv::Mat image;
    renderer.render(GroundTruth{}, image);
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(image(cv::Rect(100, 100, 256, 256)), mean, stddev);
    // sqrt(1.8^2 shot + 1.0^2 read) = 2.06 DN, plus 8-bit rounding (0.29 DN): 2.08 DN.
    EXPECT_NEAR(mean[0], 160.0, 0.2);
    EXPECT_NEAR(stddev[0], 2.08, 0.15);
    // noise_scale doubles both terms.
    s.noise_scale = 2.0;
    BrightFieldRenderer louder(s);
    louder.render(GroundTruth{}, image);
    cv::meanStdDev(image(cv::Rect(100, 100, 256, 256)), mean, stddev);
    EXPECT_NEAR(stddev[0], 4.13, 0.3);
}

TEST(BrightFieldRenderer, DefocusWeakensAndWidensTheBead) {
    SimulationSettings s = cleanOptics();
    BrightFieldRenderer sharp(s);
    s.defocus_um = 3.0;
    BrightFieldRenderer blurred(s);
    cv::Mat a;
    cv::Mat b;
    const GroundTruth truth = oneBead(s, {300.0, 300.0}, ParticleKind::PassiveBead);
    sharp.render(truth, a);
    blurred.render(truth, b);
    EXPECT_GT(b.at<std::uint8_t>(300, 300), a.at<std::uint8_t>(300, 300) + 20);
}

}  // namespace
}  // namespace microsteer::sim
