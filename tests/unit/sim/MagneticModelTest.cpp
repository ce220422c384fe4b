// The two magnetic models against their torque laws, and the tilt under B_z.

#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/core/Angles.h"
#include "microsteer/sim/MagneticModel.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {
namespace {

SimulationSettings withModel(MagneticModelKind kind) {
    SimulationSettings s;
    s.magnetic_model = kind;
    return s;
}

// Yaw rate of a bead with offset 0 whose heading is `misalignment` behind an in-plane field.
double yawRate(const MagneticModel& m, double b_mT, double misalignment_rad) {
    return m.respond({b_mT, 0.0, 0.0}, -misalignment_rad, 0.0, 1.0).yaw_rate_rad_s;
}

TEST(MagneticModel, InducedTorqueHasTheSin2DeltaShape) {
    const MagneticModel model(withModel(MagneticModelKind::Induced));
    const double amplitude = yawRate(model, 1.0, degToRad(45.0));
    for (int deg = -180; deg <= 180; deg += 10) {
        const double delta = degToRad(deg);
        EXPECT_NEAR(yawRate(model, 1.0, delta), amplitude * std::sin(2.0 * delta), 1e-9 * amplitude)
            << deg << " deg";
    }
    // By hand: V = pi a^2 t0 = 2.602e-19 m^3, chi_easy - chi_hard = 4 - 2; torque amplitude
    // V (chi_e - chi_h) B^2 / (2 mu0) = 2.071e-19 N m at 1 mT over 8 pi eta a^3 = 2.903e-19 N m s.
    EXPECT_NEAR(amplitude, 0.7134, 0.004);
}

TEST(MagneticModel, InducedTorqueGrowsAsBSquaredThenLinearlyAboveSaturation) {
    const MagneticModel model(withModel(MagneticModelKind::Induced));
    const double delta = degToRad(30.0);
    EXPECT_NEAR(yawRate(model, 2.0, delta), 4.0 * yawRate(model, 1.0, delta),
                1e-9 * yawRate(model, 1.0, delta));
    // mu0 N_easy M_s = 4 pi 1e-7 * 0.25 * 4.85e5 A/m = 152 mT.
    EXPECT_NEAR(model.cap().easy_saturation_field_mT(), 152.4, 0.2);
    // Far above saturation the moment is M_s V whatever the field: the torque grows as B.
    const double r_1T = yawRate(model, 1000.0, delta);
    EXPECT_NEAR(yawRate(model, 2000.0, delta), 2.0 * r_1T, 1e-9 * r_1T);
    // ... and stays well below the B^2 law extrapolated from 1 mT (0.17 of it at 1 T).
    EXPECT_LT(r_1T, 0.5 * 1e6 * yawRate(model, 1.0, delta));
}

TEST(MagneticModel, DipoleIsTheFixedMomentLawWhenTheFieldIsInPlane) {
    SimulationSettings s = withModel(MagneticModelKind::Dipole);
    const MagneticModel model(s);
    for (int deg = -170; deg <= 180; deg += 17) {
        const double heading = degToRad(deg);
        const MagneticResponse r = model.respond({0.6, 0.8, 0.0}, heading, 0.3, 1.7);
        EXPECT_NEAR(
            r.yaw_rate_rad_s,
            s.torque_gain_rad_per_s_mT * 1.0 * std::sin(std::atan2(0.8, 0.6) - heading - 0.3),
            1e-12);
        EXPECT_EQ(r.tilt_rad, 0.0);
        EXPECT_EQ(r.speed_factor, 1.0);
        EXPECT_EQ(r.propulsion_turn_rad, 0.0);
    }
}

TEST(MagneticModel, BzTiltsTheMomentToTheFieldsElevationInBothModels) {
    for (MagneticModelKind kind : {MagneticModelKind::Dipole, MagneticModelKind::Induced}) {
        SimulationSettings s = withModel(kind);
        const MagneticModel model(s);
        // Field 1 mT in plane along +x plus 1 mT up: elevation 45 deg.
        const MagneticResponse aligned = model.respond({1.0, 0.0, 1.0}, 0.0, 0.0, 1.0);
        EXPECT_NEAR(aligned.tilt_rad, degToRad(45.0), 1e-12);
        // alpha = 0: the propulsion axis is the moment's, so it tilts as much: cos 45 deg.
        EXPECT_NEAR(aligned.speed_factor, std::cos(degToRad(45.0)), 1e-12);
        EXPECT_NEAR(aligned.propulsion_turn_rad, 0.0, 1e-12);
        // alpha = 90 deg: the pitch axis is the propulsion axis; nothing changes in plane.
        const MagneticResponse across = model.respond({1.0, 0.0, 1.0}, -kPi / 2, kPi / 2, 1.0);
        EXPECT_NEAR(across.speed_factor, 1.0, 1e-12);
        EXPECT_NEAR(across.propulsion_turn_rad, 0.0, 1e-12);
        // alpha = 60 deg: the in-plane propulsion turns toward the moment.
        const MagneticResponse oblique =
            model.respond({1.0, 0.0, 1.0}, -degToRad(60.0), degToRad(60.0), 1.0);
        const double along = 0.5 * std::cos(degToRad(45.0));
        const double across60 = std::sin(degToRad(60.0));
        EXPECT_NEAR(oblique.speed_factor, std::hypot(along, across60), 1e-12);
        EXPECT_NEAR(oblique.propulsion_turn_rad, degToRad(60.0) + std::atan2(-across60, along),
                    1e-12);
    }
}

TEST(MagneticModel, BzReducesTheInPlaneTorque) {
    const double delta = degToRad(30.0);
    // Dipole: the in-plane part of the moment is m cos(tilt).
    const MagneticModel dipole(withModel(MagneticModelKind::Dipole));
    const double flat = dipole.respond({1.0, 0.0, 0.0}, -delta, 0.0, 1.0).yaw_rate_rad_s;
    const double tilted = dipole.respond({1.0, 0.0, 0.5}, -delta, 0.0, 1.0).yaw_rate_rad_s;
    EXPECT_NEAR(tilted, flat * std::cos(std::atan(0.5)), 1e-12);
    // Induced: (B.a)(a x B)_z with a at the elevation eps: B_xy^2 cos^2(eps) sin(delta)
    // (cos(eps)^2 cos(delta) + sin(eps)^2) * (chi_e - chi_h) V / mu0, below 1 for eps > 0.
    const MagneticModel induced(withModel(MagneticModelKind::Induced));
    const double iflat = induced.respond({1.0, 0.0, 0.0}, -delta, 0.0, 1.0).yaw_rate_rad_s;
    const double itilted = induced.respond({1.0, 0.0, 0.5}, -delta, 0.0, 1.0).yaw_rate_rad_s;
    const double eps = std::atan(0.5);
    const double b2 = 1.25;  // |B|^2 in mT^2
    const double expected =
        b2 * std::cos(eps) * std::cos(eps) * std::sin(delta) *
        (std::cos(eps) * std::cos(eps) * std::cos(delta) + std::sin(eps) * std::sin(eps));
    EXPECT_NEAR(itilted / iflat, expected / (std::sin(delta) * std::cos(delta)), 1e-9);
}

// Lone robot, no thermal noise: a clean kinematic check through the whole world.
SimulationSettings quietRobot(MagneticModelKind kind, double offset_deg, double heading_deg) {
    SimulationSettings s = withModel(kind);
    s.distractor_count = 0;
    s.brownian = false;
    s.intrinsic_turn_rate_deg_s = 0.0;
    s.offset_deg = offset_deg;
    s.start_heading_deg = heading_deg;
    return s;
}

CoilCurrents_A currents(double bx_mT, double by_mT, double bz_mT) {
    return {bx_mT, bx_mT, by_mT, by_mT, bz_mT, bz_mT};  // ideal pairs: 1 mT/A a pair
}

// The field turned by 170 deg (a reversal that is not quite one, so that the dipole is not left
// at its unstable balance): the dipole follows it round, the easy axis takes the near way.
double headingChangeAfterAlmostReversing(World& world, double b_mT) {
    world.setCoilCurrents(currents(b_mT, 0.0, 0.0));
    world.advance(10.0);
    const double h1 = world.groundTruth().particles[0].heading_rad;
    const double turned = degToRad(170.0);
    world.setCoilCurrents(currents(b_mT * std::cos(turned), b_mT * std::sin(turned), 0.0));
    world.advance(10.0);
    return wrapAngle_rad(world.groundTruth().particles[0].heading_rad - h1);
}

TEST(MagneticModel, InducedHasTwoStableHeadingsAndAFieldReversalKeepsTheHeading) {
    int forward = 0;
    int backward = 0;
    for (int start = -175; start < 180; start += 20) {  // none at the unstable 90 deg
        World world(quietRobot(MagneticModelKind::Induced, 20.0, start));
        world.setCoilCurrents(currents(2.0, 0.0, 0.0));
        world.advance(10.0);
        const double h1 = world.groundTruth().particles[0].heading_rad;
        // Stable where the easy axis (heading + 20 deg) lies along the field, either way.
        const double to_axis = wrapAngle_rad(h1 + degToRad(20.0));
        const bool ahead = std::abs(to_axis) < degToRad(1.0);
        const bool behind = std::abs(wrapAngle_rad(to_axis - kPi)) < degToRad(1.0);
        EXPECT_TRUE(ahead || behind) << "start " << start << ": " << radToDeg(h1);
        forward += ahead ? 1 : 0;
        backward += behind ? 1 : 0;
        world.setCoilCurrents(currents(-2.0, 0.0, 0.0));  // reversed exactly
        world.advance(10.0);
        const double h2 = world.groundTruth().particles[0].heading_rad;
        EXPECT_LT(std::abs(wrapAngle_rad(h2 - h1)), degToRad(1.0)) << "start " << start;
    }
    EXPECT_GE(forward, 5);
    EXPECT_GE(backward, 5);
    World world(quietRobot(MagneticModelKind::Induced, 20.0, 0.0));
    EXPECT_NEAR(radToDeg(headingChangeAfterAlmostReversing(world, 2.0)), -10.0, 1.0);
}

TEST(MagneticModel, DipoleHasOneStableHeadingAndAFieldReversalReversesIt) {
    for (int start = -170; start < 180; start += 40) {
        World world(quietRobot(MagneticModelKind::Dipole, 20.0, start));
        world.setCoilCurrents(currents(1.0, 0.0, 0.0));
        world.advance(5.0);
        const double h1 = world.groundTruth().particles[0].heading_rad;
        EXPECT_LT(std::abs(wrapAngle_rad(h1 + degToRad(20.0))), degToRad(1.0)) << start;
    }
    World world(quietRobot(MagneticModelKind::Dipole, 20.0, 0.0));
    EXPECT_NEAR(radToDeg(headingChangeAfterAlmostReversing(world, 1.0)), 170.0, 1.0);
}

TEST(MagneticModel, BzSlowsTheSwimmerInThePlaneByTheCosineOfTheTilt) {
    // alpha = 0, aligned with the field from the start: the speed seen from above is
    // v0 cos(atan(Bz / Bxy)) = 8 * 0.894 um/s at Bz = 0.5 Bxy (the lab's orient mode).
    for (MagneticModelKind kind : {MagneticModelKind::Dipole, MagneticModelKind::Induced}) {
        World world(quietRobot(kind, 0.0, 0.0));
        world.setCoilCurrents(currents(1.0, 0.0, 0.5));
        world.advance(1.0);
        const LabVec_um p0 = world.groundTruth().particles[0].position_um;
        world.advance(2.0);
        const LabVec_um p1 = world.groundTruth().particles[0].position_um;
        EXPECT_NEAR((p1 - p0).norm() / 2.0, 8.0 * std::cos(std::atan(0.5)), 0.01);
    }
}

}  // namespace
}  // namespace microsteer::sim
