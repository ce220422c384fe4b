// The realism of the picture (issue 15): mottled illumination, specks, stuck and out-of-focus
// beads, the photon-counting camera with 8- or 12-bit output, and the `realistic` preset.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "microsteer/core/Angles.h"
#include "microsteer/sim/BeadProfile.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulatedRig.h"
#include "microsteer/sim/WorldPreset.h"

namespace microsteer::sim {
namespace {

SimulationSettings smallClean() {
    SimulationSettings s;
    s.width_px = 320;
    s.height_px = 256;
    s.noise_scale = 0.0;
    s.vignetting = 0.0;
    s.illumination_gradient = 0.0;
    return s;
}

cv::Mat renderEmpty(const SimulationSettings& s) {
    BrightFieldRenderer r(s);
    cv::Mat out;
    r.render(GroundTruth{}, out);
    return out;
}

cv::Mat asFloat(const cv::Mat& m) {
    cv::Mat f;
    m.convertTo(f, CV_32F);
    return f;
}

TEST(RealisticFrames, MottleHasTheConfiguredRelativeRms) {
    SimulationSettings s = smallClean();
    s.width_px = 1024;
    s.height_px = 1024;
    s.illumination_mottle = 0.03;
    s.illumination_mottle_scale_um = 20.0;
    BrightFieldRenderer r(s);
    std::vector<double> values;
    for (int row = 0; row < s.height_px; row += 4)
        for (int col = 0; col < s.width_px; col += 4)
            values.push_back(r.illumination_DN(col, row) / s.background_DN);
    double mean = 0.0;
    for (double v : values)
        mean += v;
    mean /= static_cast<double>(values.size());
    double var = 0.0;
    for (double v : values)
        var += (v - mean) * (v - mean);
    const double rms = std::sqrt(var / static_cast<double>(values.size()));
    EXPECT_NEAR(mean, 1.0, 0.01);
    EXPECT_NEAR(rms, 0.03, 0.006);
    // Smooth: neighbouring pixels differ by far less than the rms.
    const double step = std::abs(r.illumination_DN(500, 500) - r.illumination_DN(501, 500));
    EXPECT_LT(step / s.background_DN, 0.003);
}

TEST(RealisticFrames, SpecksAreStaticDarkAndBright) {
    SimulationSettings s = smallClean();
    s.speck_count = 60;
    const cv::Mat a = asFloat(renderEmpty(s));
    EXPECT_LT(*std::min_element(a.begin<float>(), a.end<float>()), s.background_DN - 10.0);
    EXPECT_GT(*std::max_element(a.begin<float>(), a.end<float>()), s.background_DN + 5.0);
    // Fixed in the image: a second renderer of the same seed, and a second frame, agree.
    EXPECT_EQ(cv::norm(a, asFloat(renderEmpty(s)), cv::NORM_INF), 0.0);
    SimulationSettings other = s;
    other.seed = 2;
    EXPECT_GT(cv::norm(a, asFloat(renderEmpty(other)), cv::NORM_INF), 10.0);
}

TEST(RealisticFrames, StuckBeadsLookLikeBeadsAndDoNotMove) {
    SimulationSettings s = smallClean();
    s.stuck_bead_count = 2;
    BrightFieldRenderer r(s);
    cv::Mat first;
    cv::Mat second;
    r.render(GroundTruth{}, first);
    r.render(GroundTruth{}, second);
    EXPECT_EQ(cv::norm(first, second, cv::NORM_INF), 0.0);
    // Two in-focus dark discs: about 2 pi a^2 pixels well below the background.
    const double a_px = s.bead_radius_um / s.um_per_px;
    const cv::Mat f = asFloat(first);
    const int dark = cv::countNonZero(f < 0.75 * s.background_DN);
    EXPECT_GT(dark, 0.8 * 2.0 * kPi * a_px * a_px * 0.5);
    EXPECT_LT(dark, 2.2 * kPi * a_px * a_px);
    EXPECT_LT(*std::min_element(f.begin<float>(), f.end<float>()), 0.5 * s.background_DN);
}

// An out-of-focus bead is fainter and spread over a larger area than an in-focus one.
TEST(RealisticFrames, OutOfFocusBeadsAreLargerAndFainter) {
    const double um_per_px = 0.345;
    std::vector<float> in_focus(128 * 128, 100.0f);
    std::vector<float> blurred(128 * 128, 100.0f);
    multiplyBead(FloatImageView{in_focus.data(), 128, 128}, PixelVec{64, 64},
                 beadLookAtDefocus(2.35, 0.0, um_per_px));
    BeadLook far = beadLookAtDefocus(2.35, 10.0, um_per_px);
    EXPECT_LT(far.contrast, 0.2);
    EXPECT_GT(far.edge_sigma_px, 5.0 * beadLookAtDefocus(2.35, 0.0, um_per_px).edge_sigma_px);
    multiplyBead(FloatImageView{blurred.data(), 128, 128}, PixelVec{64, 64}, far);
    const auto deepest = [](const std::vector<float>& v) {
        return *std::min_element(v.begin(), v.end());
    };
    const auto touched = [](const std::vector<float>& v) {
        return std::count_if(v.begin(), v.end(),
                             [](float x) { return std::abs(x - 100.f) > 0.5f; });
    };
    EXPECT_LT(deepest(in_focus), 50.0f);
    EXPECT_GT(deepest(blurred), 85.0f);
    EXPECT_GT(touched(blurred), 2 * touched(in_focus));
}

struct PatchStats {
    double mean;
    double stddev;
};

PatchStats centreStats(const cv::Mat& frame) {
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(
        asFloat(frame(cv::Rect(frame.cols / 4, frame.rows / 4, frame.cols / 2, frame.rows / 2))),
        mean, stddev);
    return {mean[0], stddev[0]};
}

TEST(RealisticFrames, PhotonCounterNoiseFollowsElectrons) {
    SimulationSettings s = smallClean();
    s.noise_scale = 1.0;
    s.camera_full_well_e = 2000.0;  // few electrons: the shot noise is large and clear
    s.camera_read_noise_e = 20.0;
    const cv::Mat frame = renderEmpty(s);
    ASSERT_EQ(frame.type(), CV_8UC1);
    const double electrons = s.camera_full_well_e * s.background_DN / 255.0;
    const double gain_e_per_ADU = s.camera_full_well_e / 255.0;
    const double expected = std::sqrt(electrons + 20.0 * 20.0) / gain_e_per_ADU;
    const PatchStats st = centreStats(frame);
    EXPECT_NEAR(st.mean, s.background_DN, 0.5);
    EXPECT_NEAR(st.stddev, expected, 0.06 * expected);
    // Read noise alone shows at no light: the shot part scales with the signal.
    SimulationSettings dark = s;
    dark.camera_read_noise_e = 0.0;
    EXPECT_NEAR(centreStats(renderEmpty(dark)).stddev, std::sqrt(electrons) / gain_e_per_ADU,
                0.06 * expected);
}

TEST(RealisticFrames, TwelveBitFramesAreSixteenBitWithValuesUpTo4095) {
    SimulationSettings s = smallClean();
    s.noise_scale = 1.0;
    s.camera_full_well_e = 10000.0;
    s.camera_read_noise_e = 5.0;
    s.camera_bit_depth = 12;
    s.background_DN = 250.0;  // bright enough that noise reaches the top of the range
    const cv::Mat frame = renderEmpty(s);
    ASSERT_EQ(frame.type(), CV_16UC1);
    double lo = 0.0;
    double hi = 0.0;
    cv::minMaxLoc(frame, &lo, &hi);
    EXPECT_LE(hi, 4095.0);
    EXPECT_GT(hi, 4000.0);
    s.background_DN = 160.0;
    const PatchStats st = centreStats(renderEmpty(s));
    EXPECT_NEAR(st.mean, 160.0 * 4095.0 / 255.0, 3.0);
    const double gain = 10000.0 / 4095.0;
    const double electrons = 10000.0 * 160.0 / 255.0;
    EXPECT_NEAR(st.stddev, std::sqrt(electrons + 25.0) / gain, 2.0);
}

TEST(RealisticFrames, TwelveBitNeedsGrey) {
    SimulationSettings s;
    s.camera_bit_depth = 12;
    s.color = SimulatedColor::Bgr8;
    EXPECT_THROW(s.validate(), std::invalid_argument);
    s.color = SimulatedColor::Mono8;
    EXPECT_NO_THROW(s.validate());
    s.camera_bit_depth = 10;
    EXPECT_THROW(s.validate(), std::invalid_argument);
}

TEST(RealisticFrames, PresetTurnsTheRealismOnAndDefaultTurnsItOff) {
    SimulationSettings s;
    s.seed = 9;
    s.speed_um_s = 5.0;
    applyWorldPreset(WorldPreset::Realistic, s);
    EXPECT_NO_THROW(s.validate());
    EXPECT_GT(s.illumination_mottle, 0.0);
    EXPECT_GT(s.speck_count, 0);
    EXPECT_GT(s.stuck_bead_count, 0);
    EXPECT_GT(s.out_of_focus_count, 0);
    EXPECT_GT(s.camera_full_well_e, 0.0);
    EXPECT_EQ(s.camera_bit_depth, 12);
    EXPECT_EQ(s.seed, 9u);
    EXPECT_EQ(s.speed_um_s, 5.0);
    applyWorldPreset(WorldPreset::Default, s);
    const SimulationSettings d;
    EXPECT_EQ(s.speck_count, d.speck_count);
    EXPECT_EQ(s.camera_bit_depth, d.camera_bit_depth);
    EXPECT_EQ(s.camera_full_well_e, d.camera_full_well_e);
    EXPECT_EQ(s.speed_um_s, 5.0);
    EXPECT_EQ(parseWorldPreset("realistic"), WorldPreset::Realistic);
    EXPECT_EQ(parseWorldPreset("default"), WorldPreset::Default);
    EXPECT_FALSE(parseWorldPreset("Realistic").has_value());
}

// The whole microscope delivers the realistic frames, 12-bit in CV_16U, with the robot
// still drawn at its ground truth (a dark disc where the truth says).
TEST(RealisticFrames, MicroscopeDeliversRealisticTwelveBitFrames) {
    SimulationSettings s;
    applyWorldPreset(WorldPreset::Realistic, s);
    SimulatedRig rig = makeSimulatedRig(s);
    for (int i = 0; i < 3; ++i) {
        Result<camera::FramePtr> f = rig.camera->grab(std::chrono::milliseconds(1000));
        ASSERT_TRUE(f.ok());
        const cv::Mat& image = (*f)->image;
        ASSERT_EQ(image.type(), CV_16UC1);
        const ParticleTruth& robot = (*f)->ground_truth->particles.front();
        const PixelVec c = s.imageToLab().toPixels(robot.position_um);
        const double centre = image.at<std::uint16_t>(static_cast<int>(std::lround(c.y)),
                                                      static_cast<int>(std::lround(c.x)));
        EXPECT_LT(centre, 0.8 * 160.0 * 4095.0 / 255.0);
    }
}

}  // namespace
}  // namespace microsteer::sim
