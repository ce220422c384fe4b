// The world's physics against the statistics it must reproduce.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "microsteer/core/Angles.h"
#include "microsteer/sim/NearWall.h"
#include "microsteer/sim/StokesEinstein.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {
namespace {

SimulationSettings loneRobot(std::uint64_t seed) {
    SimulationSettings s;
    s.seed = seed;
    s.distractor_count = 0;
    return s;
}

// Currents for an in-plane field of `b_mT` at `angle_rad` with the ideal pairs (1 mT/A a pair).
CoilCurrents_A currentsFor(double b_mT, double angle_rad) {
    const double ix = b_mT * std::cos(angle_rad);
    const double iy = b_mT * std::sin(angle_rad);
    return {ix, ix, iy, iy, 0.0, 0.0};
}

TEST(StokesEinstein, MatchesHandComputedValuesForA4p7umBeadIn25CWater) {
    // kT = 4.116e-21 J; 6 pi eta a = 3.942e-8 N s/m; 8 pi eta a^3 = 2.903e-19 N m s.
    EXPECT_NEAR(translationalDiffusion_um2_s(2.35, 25.0, 0.890), 0.1044, 0.0005);
    EXPECT_NEAR(rotationalDiffusion_rad2_s(2.35, 25.0, 0.890), 0.01418, 0.00005);
}

TEST(World, RobotIsParticleZeroAtTheCentreOfTheView) {
    SimulationSettings s;
    s.offset_deg = 40.0;
    const World world(s);
    const GroundTruth truth = world.groundTruth();
    ASSERT_EQ(truth.particles.size(), 7u);
    EXPECT_EQ(truth.particles[0].id, 0);
    EXPECT_EQ(truth.particles[0].kind, ParticleKind::Robot);
    const PixelVec px = world.imageToLab().toPixels(truth.particles[0].position_um);
    EXPECT_NEAR(px.x, 639.5, 1e-9);
    EXPECT_NEAR(px.y, 511.5, 1e-9);
    EXPECT_NEAR(truth.particles[0].moment_offset_rad, degToRad(40.0), 1e-12);
    int swimmers = 0;
    int passive = 0;
    for (const ParticleTruth& p : truth.particles) {
        swimmers += p.kind == ParticleKind::OtherSwimmer;
        passive += p.kind == ParticleKind::PassiveBead;
        EXPECT_TRUE(p.in_view);
    }
    EXPECT_EQ(swimmers, 3);
    EXPECT_EQ(passive, 3);
}

TEST(World, InConstantFieldHeadingConvergesToFieldMinusOffsetAndSpeedToV0) {
    const double theta_b = degToRad(30.0);
    double sum_sin = 0.0;
    double sum_cos = 0.0;
    double speed_sum = 0.0;
    int speed_samples = 0;
    constexpr int kSeeds = 40;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        World world(loneRobot(static_cast<std::uint64_t>(seed)));  // alpha uniform per seed
        world.setCoilCurrents(currentsFor(1.0, theta_b));
        world.advance(2.0);  // 4 alignment times at 1 mT
        LabVec_um last = world.groundTruth().particles[0].position_um;
        for (int k = 0; k < 10; ++k) {
            world.advance(1.0);
            const ParticleTruth robot = world.groundTruth().particles[0];
            const double error =
                wrapAngle_rad(robot.heading_rad - (theta_b - robot.moment_offset_rad));
            sum_sin += std::sin(error);
            sum_cos += std::cos(error);
            speed_sum += (robot.position_um - last).norm() / 1.0;
            last = robot.position_um;
            ++speed_samples;
        }
        const FieldVector_mT b = world.field_mT();
        EXPECT_NEAR(b.x, std::cos(theta_b), 1e-9);
        EXPECT_NEAR(b.y, std::sin(theta_b), 1e-9);
    }
    // Expected: a steady lag of asin(omega0 / (k B)) = asin(0.105 / 6) = 1.0 deg behind the
    // field, thermal spread sqrt(D_r / (k B)) ~ 2.7 deg per sample; the circular mean over 400
    // samples is within 3 deg of theta_B - alpha unless the torque law is wrong.
    const double mean_error_deg = radToDeg(std::atan2(sum_sin, sum_cos));
    EXPECT_NEAR(mean_error_deg, 0.0, 3.0);
    // Chord speed over 1 s: v0 minus the curvature loss (<0.1 %) plus Brownian (+0.3 %);
    // 3 % catches any error in the propulsion term.
    EXPECT_NEAR(speed_sum / speed_samples, 8.0, 0.24);
}

TEST(World, WithoutFieldHeadingDecorrelatesAtTheRotationalDiffusionRate) {
    constexpr int kSeeds = 40;
    constexpr int kDuration_s = 200;
    double sum1 = 0.0;
    double sum5 = 0.0;
    int n1 = 0;
    int n5 = 0;
    double d_r = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        SimulationSettings s = loneRobot(static_cast<std::uint64_t>(seed));
        s.intrinsic_turn_rate_deg_s = 0.0;
        World world(s);
        d_r = world.rotationalDiffusion_rad2_s();
        std::vector<double> heading;
        for (int t = 0; t <= kDuration_s; ++t) {
            heading.push_back(world.groundTruth().particles[0].heading_rad);
            world.advance(1.0);
        }
        for (int t = 0; t + 5 <= kDuration_s; ++t) {
            sum1 += std::cos(heading[t + 1] - heading[t]);
            sum5 += std::cos(heading[t + 5] - heading[t]);
            ++n1;
            ++n5;
        }
    }
    // <cos dphi> = exp(-D_r t), so -ln<cos dphi> / t estimates D_r (0.0142 rad^2/s).
    // At 1 s the 7800 windows are independent and cos dphi has a spread of 2 D_r t / sqrt(2):
    // the estimate's standard error is 1.6 %, so 8 % is 5 sigma. At 5 s (overlapping windows)
    // it is ~7 %: 25 %.
    const double d1 = -std::log(sum1 / n1) / 1.0;
    const double d5 = -std::log(sum5 / n5) / 5.0;
    EXPECT_NEAR(d1, d_r, 0.08 * d_r);
    EXPECT_NEAR(d5, d_r, 0.25 * d_r);
}

TEST(World, PassiveBeadMeanSquareDisplacementIs4DtT) {
    constexpr int kSeeds = 20;
    constexpr int kDuration_s = 100;
    double sum1 = 0.0;
    double sum5 = 0.0;
    int n1 = 0;
    int n5 = 0;
    double d_t = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        SimulationSettings s = loneRobot(static_cast<std::uint64_t>(seed));
        s.distractor_count = 4;
        s.distractor_swimmer_fraction = 0.0;
        s.speed_um_s = 0.0;
        World world(s);
        // The passive beads carry no cap: they sediment less close to the wall than the robot.
        d_t = translationalDiffusion_um2_s(s.bead_radius_um, s.temperature_C, s.viscosity_mPa_s) /
              parallelTranslationDragFactor(wallGapOverRadius(s, s.bead_radius_um, false));
        std::vector<GroundTruth> history;
        for (int t = 0; t <= kDuration_s; ++t) {
            history.push_back(world.groundTruth());
            world.advance(1.0);
        }
        for (std::size_t i = 0; i < history[0].particles.size(); ++i) {
            if (history[0].particles[i].kind != ParticleKind::PassiveBead) {
                continue;
            }
            for (int t = 0; t + 5 <= kDuration_s; ++t) {
                const LabVec_um p0 = history[t].particles[i].position_um;
                sum1 += (history[t + 1].particles[i].position_um - p0).squaredNorm();
                sum5 += (history[t + 5].particles[i].position_um - p0).squaredNorm();
                ++n1;
                ++n5;
            }
        }
    }
    // 2-D: MSD = 4 D_t t (0.42 um^2 at 1 s). The 1 s estimate has 7600 independent samples of
    // relative spread 1, so 1.1 % standard error; 6 % is > 5 sigma. The 5 s one, with
    // overlapping windows, has ~2.5 % standard error: 10 %.
    EXPECT_NEAR(sum1 / n1, 4.0 * d_t * 1.0, 0.06 * 4.0 * d_t * 1.0);
    EXPECT_NEAR(sum5 / n5, 4.0 * d_t * 5.0, 0.10 * 4.0 * d_t * 5.0);
}

TEST(World, ParticlesNeverOverlap) {
    SimulationSettings s;
    s.distractor_count = 60;  // crowded, so collisions happen
    s.debris_count = 10;
    s.seed = 5;
    World world(s);
    double worst_overlap_um = 0.0;
    for (int frame = 0; frame < 600; ++frame) {
        world.advance(1.0 / 30.0);
        const GroundTruth truth = world.groundTruth();
        for (std::size_t i = 0; i < truth.particles.size(); ++i) {
            for (std::size_t j = i + 1; j < truth.particles.size(); ++j) {
                const ParticleTruth& a = truth.particles[i];
                const ParticleTruth& b = truth.particles[j];
                const double gap =
                    (a.position_um - b.position_um).norm() - a.radius_um - b.radius_um;
                worst_overlap_um = std::max(worst_overlap_um, -gap);
            }
        }
    }
    // A swimmer pushing head-on stays ~0.08 um outside contact; Brownian kicks are 0.01 um a
    // step. Anything beyond 0.05 um of overlap means the repulsion is broken.
    EXPECT_LT(worst_overlap_um, 0.05);
}

TEST(World, TrajectoryDoesNotDependOnHowTimeIsSliced) {
    World by_frames(loneRobot(3));
    World by_halves(loneRobot(3));
    for (int i = 0; i < 300; ++i) {
        by_frames.advance(1.0 / 30.0);
    }
    for (int i = 0; i < 20; ++i) {
        by_halves.advance(0.5);
    }
    EXPECT_DOUBLE_EQ(by_frames.time_s(), by_halves.time_s());
    const ParticleTruth a = by_frames.groundTruth().particles[0];
    const ParticleTruth b = by_halves.groundTruth().particles[0];
    EXPECT_EQ(a.position_um, b.position_um);
    EXPECT_EQ(a.heading_rad, b.heading_rad);
}

TEST(World, SameSeedSameWorldDifferentSeedDifferentWorld) {
    World a(SimulationSettings{});
    World b(SimulationSettings{});
    SimulationSettings other;
    other.seed = 2;
    World c(other);
    a.advance(3.0);
    b.advance(3.0);
    c.advance(3.0);
    EXPECT_EQ(a.groundTruth().particles[0].position_um, b.groundTruth().particles[0].position_um);
    EXPECT_NE(a.groundTruth().particles[0].position_um, c.groundTruth().particles[0].position_um);
}

TEST(World, OffsetDriftsAsARandomWalkWithTheStatedRmsPerMinute) {
    double sum_sq = 0.0;
    constexpr int kSeeds = 60;
    for (int seed = 1; seed <= kSeeds; ++seed) {
        SimulationSettings s = loneRobot(static_cast<std::uint64_t>(seed));
        s.offset_drift_deg_per_min = 10.0;
        World world(s);
        const double alpha0 = world.groundTruth().particles[0].moment_offset_rad;
        world.advance(60.0);
        const double d = wrapAngle_rad(world.groundTruth().particles[0].moment_offset_rad - alpha0);
        sum_sq += d * d;
    }
    // RMS over 60 walks has ~9 % standard error; 30 % tolerance.
    EXPECT_NEAR(radToDeg(std::sqrt(sum_sq / kSeeds)), 10.0, 3.0);
}

TEST(World, SteadyOffsetDriftIsDeterministic) {
    SimulationSettings s = loneRobot(1);
    s.offset_deg = 10.0;
    s.offset_steady_drift_deg_per_min = 6.0;
    World world(s);
    world.advance(30.0);
    EXPECT_NEAR(radToDeg(world.groundTruth().particles[0].moment_offset_rad), 13.0, 1e-6);
}

TEST(World, ARobotSwimmingOutOfTheViewIsReportedOutOfView) {
    SimulationSettings s = loneRobot(1);
    s.start_position_um = LabVec_um{435.0, 150.0};  // 6 um from the right edge (441 um)
    s.start_heading_deg = 0.0;
    s.intrinsic_turn_rate_deg_s = 0.0;
    World world(s);
    EXPECT_TRUE(world.groundTruth().particles[0].in_view);
    world.advance(5.0);  // 40 um further right
    EXPECT_FALSE(world.groundTruth().particles[0].in_view);
}

TEST(World, RejectsImpossibleSettings) {
    SimulationSettings s;
    s.fps = 0.0;
    EXPECT_THROW(World{s}, std::invalid_argument);
}

}  // namespace
}  // namespace microsteer::sim
