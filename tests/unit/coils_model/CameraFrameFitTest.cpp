// The camera-to-coil frame fitted from field headings and the motion they caused.

#include "microsteer/coils/CameraFrameFit.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "microsteer/core/Angles.h"

namespace microsteer::coils {
namespace {

// The motion a robot with moment offset `alpha_deg` makes in the image of a camera whose
// true frame is `truth`, for the field at each heading, with Gaussian angle noise.
std::vector<FrameSample> observe(const CameraToCoilFrame& truth, double alpha_deg, int headings,
                                 double noise_deg, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, degToRad(noise_deg));
    std::vector<FrameSample> samples;
    for (int k = 0; k < headings; ++k) {
        const double field = 2.0 * kPi * k / headings;
        const double motion_coil = field - degToRad(alpha_deg);
        const FieldVector_mT lab =
            truth.toLab(FieldVector_mT{std::cos(motion_coil), std::sin(motion_coil), 0.0});
        samples.push_back({field, std::atan2(lab.y, lab.x) + noise(rng)});
    }
    return samples;
}

double angleBetween_deg(double a_deg, double b_deg) {
    return radToDeg(wrapAngle_rad(degToRad(a_deg - b_deg)));
}

TEST(CameraFrameFit, RecoversRotationAndMirrorTheOffsetAddsToTheRotation) {
    for (const bool mirror : {false, true}) {
        for (const double rotation : {0.0, 70.0, -135.0, 180.0}) {
            for (const double alpha : {0.0, 25.0, -90.0}) {
                const CameraToCoilFrame truth(rotation, mirror);
                const auto samples = observe(truth, alpha, 8, 3.0, 11);
                const auto fit = fitCameraToCoilFrame(samples);
                ASSERT_TRUE(fit.ok()) << fit.error().message;
                EXPECT_EQ(fit->frame.mirrored(), mirror) << rotation << " " << alpha;
                EXPECT_NEAR(angleBetween_deg(fit->frame.rotation_deg(), rotation + alpha), 0.0, 4.0)
                    << rotation << " " << alpha;
                EXPECT_TRUE(fit->confident) << fit->verdict;
                EXPECT_LT(fit->residual_rms_deg, 6.0);
                EXPECT_GT(fit->other_residual_rms_deg, 60.0);
                EXPECT_GT(fit->rotation_sigma_deg, 0.0);
            }
        }
    }
}

// With the fitted frame, a field heading makes the robot move that way in the image.
TEST(CameraFrameFit, TheFittedFrameMakesTheRobotGoWhereTheFieldPoints) {
    const CameraToCoilFrame truth(70.0, true);
    const double alpha = 30.0;
    const auto fit = fitCameraToCoilFrame(observe(truth, alpha, 6, 0.0, 1));
    ASSERT_TRUE(fit.ok());
    for (double lab_deg = -170.0; lab_deg < 180.0; lab_deg += 20.0) {
        const double a = degToRad(lab_deg);
        const FieldVector_mT coil = fit->frame.toCoil(FieldVector_mT{std::cos(a), std::sin(a), 0});
        const double motion_coil = std::atan2(coil.y, coil.x) - degToRad(alpha);
        const FieldVector_mT seen =
            truth.toLab(FieldVector_mT{std::cos(motion_coil), std::sin(motion_coil), 0.0});
        EXPECT_NEAR(angleBetween_deg(radToDeg(std::atan2(seen.y, seen.x)), lab_deg), 0.0, 1e-6);
    }
}

TEST(CameraFrameFit, NoisyMotionIsNotConfident) {
    const auto fit = fitCameraToCoilFrame(observe(CameraToCoilFrame(10.0, false), 0.0, 8, 40.0, 5));
    ASSERT_TRUE(fit.ok());
    EXPECT_FALSE(fit->confident);
    EXPECT_NE(fit->verdict.find("not confident"), std::string::npos);
}

TEST(CameraFrameFit, RefusesTooFewOrUninformativeHeadings) {
    const CameraToCoilFrame truth(20.0, false);
    EXPECT_FALSE(fitCameraToCoilFrame(observe(truth, 0.0, 2, 0.0, 1)).ok());
    // Headings on one axis only (0 and 180 deg, repeated): a mirror looks like a rotation.
    std::vector<FrameSample> axis = observe(truth, 0.0, 2, 0.0, 1);
    axis.push_back(axis.front());
    const auto fit = fitCameraToCoilFrame(axis);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("one axis"), std::string::npos);
    std::vector<FrameSample> bad = observe(truth, 0.0, 4, 0.0, 1);
    bad[1].motion_heading_lab_rad = std::nan("");
    EXPECT_FALSE(fitCameraToCoilFrame(bad).ok());
}

}  // namespace
}  // namespace microsteer::coils
