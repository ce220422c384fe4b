#include "microsteer/coils/CameraToCoilFrame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "RandomCoils.h"
#include "microsteer/core/Angles.h"

namespace microsteer::coils {
namespace {

constexpr double kTol = 1e-12;  // a few ulp of trigonometry on unit-size vectors

void expectNear(const FieldVector_mT& a, const FieldVector_mT& b) {
    EXPECT_NEAR(a.x, b.x, kTol);
    EXPECT_NEAR(a.y, b.y, kTol);
    EXPECT_NEAR(a.z, b.z, kTol);
}

double heading_rad(const FieldVector_mT& f) {
    return std::atan2(f.y, f.x);
}

TEST(CameraToCoilFrame, IdentityByDefault) {
    const CameraToCoilFrame frame;
    expectNear(frame.toCoil({1.0, 2.0, 3.0}), {1.0, 2.0, 3.0});
}

TEST(CameraToCoilFrame, RotationTurnsLabXIntoItsCoilDirection) {
    const CameraToCoilFrame frame(90.0, false);
    expectNear(frame.toCoil({1.0, 0.0, 0.5}), {0.0, 1.0, 0.5});
    expectNear(frame.toCoil({0.0, 1.0, 0.0}), {-1.0, 0.0, 0.0});
}

TEST(CameraToCoilFrame, MirrorFlipsLabYBeforeRotating) {
    const CameraToCoilFrame mirror(0.0, true);
    expectNear(mirror.toCoil({1.0, 2.0, 3.0}), {1.0, -2.0, 3.0});
    const CameraToCoilFrame both(90.0, true);
    expectNear(both.toCoil({0.0, 1.0, 0.0}), {1.0, 0.0, 0.0});  // y → -y → rotated to +x
}

// Why a mirror must be configured: it reverses the sense of rotation, which a heading offset
// (all that Algorithm 1 can learn) cannot represent; a rotation only adds an offset.
TEST(CameraToCoilFrame, RotationAddsAHeadingOffsetMirrorReversesTheSense) {
    const CameraToCoilFrame rotated(30.0, false);
    const CameraToCoilFrame mirrored(30.0, true);
    for (double lab_deg = -170.0; lab_deg <= 170.0; lab_deg += 10.0) {
        const double a = lab_deg * kPi / 180.0;
        const FieldVector_mT lab{std::cos(a), std::sin(a), 0.0};
        EXPECT_NEAR(std::remainder(heading_rad(rotated.toCoil(lab)) - a - kPi / 6, 2 * kPi), 0.0,
                    1e-12);
        EXPECT_NEAR(std::remainder(heading_rad(mirrored.toCoil(lab)) + a - kPi / 6, 2 * kPi), 0.0,
                    1e-12);
    }
}

TEST(CameraToCoilFrame, ToLabInvertsToCoil) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> angle(-360.0, 360.0);
    for (int n = 0; n < 1000; ++n) {
        const CameraToCoilFrame frame(angle(rng), n % 2 == 0);
        const FieldVector_mT v = testing::randomField(rng);
        const FieldVector_mT back = frame.toLab(frame.toCoil(v));
        const double scale = testing::vec(v).norm();
        EXPECT_LE((testing::vec(back) - testing::vec(v)).norm(), 1e-12 * scale);
        EXPECT_NEAR(testing::vec(frame.toCoil(v)).norm(), scale, 1e-12 * scale);  // length kept
    }
}

TEST(CameraToCoilFrame, JsonRoundTripAndErrors) {
    const CameraToCoilFrame frame(-12.5, true);
    const auto back = CameraToCoilFrame::fromJson(frame.toJson());
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->rotation_deg(), -12.5);
    EXPECT_TRUE(back->mirrored());

    const auto typo = CameraToCoilFrame::fromJson(R"({"rotation_degs": 3})", "config.json");
    ASSERT_FALSE(typo.ok());
    EXPECT_NE(typo.error().message.find("config.json"), std::string::npos);
    EXPECT_NE(typo.error().message.find("rotation_degs"), std::string::npos);
    const auto bad_mirror = CameraToCoilFrame::fromJson(R"({"mirror": 1})");
    ASSERT_FALSE(bad_mirror.ok());
    EXPECT_NE(bad_mirror.error().message.find("\"mirror\""), std::string::npos);
}

}  // namespace
}  // namespace microsteer::coils
