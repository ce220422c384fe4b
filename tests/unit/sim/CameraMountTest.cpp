// The simulated camera's mount: the world stays in the coil axes, the image (and the ground
// truth that travels with it) is turned and mirrored as configured, and the coil frame with
// the same two values undoes it.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "microsteer/coils/CameraToCoilFrame.h"
#include "microsteer/core/Angles.h"
#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::sim {
namespace {

using std::chrono::milliseconds;

TEST(CameraMount, MapsBothWaysAboutTheCentreOfTheView) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> angle(-360.0, 360.0);
    std::uniform_real_distribution<double> coordinate(-500.0, 500.0);
    const LabVec_um centre{220.6, 176.5};
    for (int n = 0; n < 200; ++n) {
        const CameraMount mount(angle(rng), n % 2 == 0, centre);
        const LabVec_um p{coordinate(rng), coordinate(rng)};
        const LabVec_um back = mount.toWorld(mount.toCamera(p));
        EXPECT_NEAR(back.x, p.x, 1e-9);
        EXPECT_NEAR(back.y, p.y, 1e-9);
        EXPECT_NEAR((mount.toCamera(centre) - centre).norm(), 0.0, 1e-9);
        // A direction maps like the difference of two points.
        const double a = degToRad(angle(rng));
        const LabVec_um d = mount.toCamera(centre + LabVec_um::fromAngle(a, 10.0)) - centre;
        EXPECT_NEAR(wrapAngle_rad(std::atan2(d.y, d.x) - mount.angleToCamera_rad(a)), 0.0, 1e-9);
    }
}

TEST(CameraMount, TheCoilFrameWithTheSameValuesUndoesIt) {
    for (const bool mirror : {false, true}) {
        const CameraMount mount(70.0, mirror, LabVec_um{});
        const coils::CameraToCoilFrame frame(70.0, mirror);
        for (double world_deg = -180.0; world_deg < 180.0; world_deg += 15.0) {
            const double a = degToRad(world_deg);
            const FieldVector_mT world{std::cos(a), std::sin(a), 0.3};
            const FieldVector_mT seen = mount.fieldToCamera(world);
            const FieldVector_mT coil = frame.toCoil(seen);
            EXPECT_NEAR(coil.x, world.x, 1e-12) << world_deg << (mirror ? " mirrored" : "");
            EXPECT_NEAR(coil.y, world.y, 1e-12) << world_deg << (mirror ? " mirrored" : "");
            EXPECT_DOUBLE_EQ(coil.z, world.z);
        }
    }
}

// A robot driven along the coils' +x axis (moment offset 0, no thermal noise) moves in the
// image at -rotation, or at +rotation behind a mirror; the ground truth says the same.
TEST(CameraMount, TheMicroscopeSeesTheWorldTurnedAndMirrored) {
    for (const bool mirror : {false, true}) {
        SimulationSettings s;
        s.distractor_count = 0;
        s.brownian = false;
        s.offset_deg = 0.0;
        s.intrinsic_turn_rate_deg_s = 0.0;
        s.camera_rotation_deg = 70.0;
        s.camera_mirror = mirror;
        auto rig = makeSimulatedRig(s);
        ASSERT_TRUE(rig.coils->arm().ok());
        ASSERT_TRUE(rig.coils->apply({1.0, 1.0, 0.0, 0.0, 0.0, 0.0}).ok());  // 1 mT along +x
        Result<camera::FramePtr> first = rig.camera->grab(milliseconds(1000));
        ASSERT_TRUE(first.ok());
        for (int n = 0; n < 60; ++n)  // the robot turns onto the field
            ASSERT_TRUE(rig.camera->grab(milliseconds(1000)).ok());
        Result<camera::FramePtr> a = rig.camera->grab(milliseconds(1000));
        for (int n = 0; n < 30; ++n)
            ASSERT_TRUE(rig.camera->grab(milliseconds(1000)).ok());
        Result<camera::FramePtr> b = rig.camera->grab(milliseconds(1000));
        ASSERT_TRUE(a.ok() && b.ok());
        const ParticleTruth& ta = a.value()->ground_truth->particles.front();
        const ParticleTruth& tb = b.value()->ground_truth->particles.front();
        const LabVec_um moved = tb.position_um - ta.position_um;
        const double seen_deg = radToDeg(std::atan2(moved.y, moved.x));
        const double expected_deg = mirror ? 70.0 : -70.0;
        EXPECT_NEAR(radToDeg(wrapAngle_rad(degToRad(seen_deg - expected_deg))), 0.0, 2.0)
            << (mirror ? "mirrored" : "turned");
        EXPECT_NEAR(radToDeg(wrapAngle_rad(tb.heading_rad - degToRad(expected_deg))), 0.0, 2.0);
        // The field in the image's frame points the same way as the motion.
        const FieldVector_mT field = b.value()->ground_truth->field_mT;
        EXPECT_NEAR(radToDeg(wrapAngle_rad(std::atan2(field.y, field.x) - degToRad(expected_deg))),
                    0.0, 2.0);
        EXPECT_TRUE(tb.in_view);
        EXPECT_NE(rig.camera->describe().find("camera turned 70 deg"), std::string::npos);
    }
}

TEST(CameraMount, TheRotationIsASettingWithARange) {
    SimulationSettings s;
    s.camera_rotation_deg = 400.0;
    EXPECT_THROW(s.validate(), std::invalid_argument);
    s.camera_rotation_deg = std::nan("");
    EXPECT_THROW(s.validate(), std::invalid_argument);
    s.camera_rotation_deg = -360.0;
    EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace microsteer::sim
