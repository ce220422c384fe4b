// Near-wall drag factors against their limits and the sedimentation height of the beads.

#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/sim/NearWall.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/sim/StokesEinstein.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {
namespace {

double gapFor(double h_over_a) {
    return h_over_a - 1.0;
}

TEST(NearWall, RotationAboutTheNormalFollowsJefferysSeries) {
    // Contact: zeta(3) = 1.2021 (the limit of the series); a 1e-6 gap is within 1e-4 of it.
    EXPECT_NEAR(normalAxisRotationDragFactor(0.0), 1.2020569, 1e-7);
    EXPECT_NEAR(normalAxisRotationDragFactor(1e-6), 1.2020569, 1e-4);
    // Far away: 1 + (a/2h)^3 + ..., i.e. 1 / (1 - x^3 / 8).
    EXPECT_NEAR(normalAxisRotationDragFactor(gapFor(10.0)), 1.0 / (1.0 - 1e-3 / 8.0), 1e-7);
    // cosh xi = h/a with xi = 1 (h/a = 1.5431): sum (sinh 1 / sinh n)^3 = 1 + 0.0340 + 0.0016
    // + ... = 1.03572 (summed by hand to n = 6).
    EXPECT_NEAR(normalAxisRotationDragFactor(std::cosh(1.0) - 1.0), 1.03572, 1e-5);
}

TEST(NearWall, ParallelTranslationJoinsLubricationToFaxen) {
    // Lubrication (Goldman, Cox & Brenner 1967) near contact.
    EXPECT_NEAR(parallelTranslationDragFactor(1e-3), -8.0 / 15.0 * std::log(1e-3) + 0.9588, 1e-12);
    // Faxen far away: 1 + 9/16 a/h to first order.
    EXPECT_NEAR(parallelTranslationDragFactor(gapFor(100.0)), 1.0 + 9.0 / 1600.0, 1e-4);
    // h/a = 1.1, Faxen's series: 1 / (1 - 0.5114 + 0.0939 - 0.1201 - 0.0388) = 2.361.
    EXPECT_NEAR(parallelTranslationDragFactor(gapFor(1.1)), 2.361, 0.002);
    // Continuous where the two forms cross (h/a ~ 1.03) and rising toward the wall.
    double previous = parallelTranslationDragFactor(1.0);
    for (double gap = 0.999; gap > 1e-4; gap *= 0.99) {
        const double f = parallelTranslationDragFactor(gap);
        EXPECT_GT(f, previous) << gap;
        EXPECT_LT(f - previous, 0.02) << gap;
        previous = f;
    }
}

TEST(NearWall, RotationAboutAParallelAxisJoinsLubricationToTheFarField) {
    EXPECT_NEAR(parallelAxisRotationDragFactor(1e-3), -0.4 * std::log(1e-3) + 0.3817, 1e-12);
    EXPECT_NEAR(parallelAxisRotationDragFactor(gapFor(10.0)), 1.0 / (1.0 - 5.0 / 16.0 * 1e-3),
                1e-9);
    // The two asymptotic forms meet at h/a = 1.1 within 0.5 %: 1.303 and 1.307.
    const double near = -0.4 * std::log(0.1) + 0.3817;
    const double far = 1.0 / (1.0 - 5.0 / 16.0 / std::pow(1.1, 3));
    EXPECT_NEAR(near / far, 1.0, 0.005);
    EXPECT_NEAR(parallelAxisRotationDragFactor(0.1), far, 1e-12);
}

TEST(NearWall, ThePapersBeadsSedimentToAFewTensOfNanometres) {
    const SimulationSettings s;
    // Polystyrene 4.7 um bead: (1050 - 997) kg/m^3 * 5.436e-17 m^3 = 2.88e-15 kg: 146 nm.
    EXPECT_NEAR(sedimentationLength_um(buoyantMass_kg(s, 2.35, false), 25.0), 0.1457, 0.002);
    // With 15 nm Ni + 40 nm Pt (pi a^2 t each): 1.913e-14 kg in all, so 21.9 nm.
    EXPECT_NEAR(sedimentationLength_um(buoyantMass_kg(s, 2.35, true), 25.0), 0.0219, 0.0005);
    SimulationSettings fixed;
    fixed.wall_gap_um = 0.235;
    EXPECT_DOUBLE_EQ(wallGapOverRadius(fixed, 2.35, true), 0.1);
}

TEST(NearWall, TheWorldsDiffusionIsTheBulkOneOverTheWallFactors) {
    SimulationSettings s;
    s.distractor_count = 0;
    const World near(s);
    const double gap = wallGapOverRadius(s, s.bead_radius_um, true);
    EXPECT_NEAR(
        near.translationalDiffusion_um2_s(),
        translationalDiffusion_um2_s(2.35, 25.0, 0.890) / parallelTranslationDragFactor(gap),
        1e-12);
    EXPECT_NEAR(near.rotationalDiffusion_rad2_s(),
                rotationalDiffusion_rad2_s(2.35, 25.0, 0.890) / normalAxisRotationDragFactor(gap),
                1e-12);
    // 21.9 nm: 3.45 times the bulk drag along the wall, 1.184 times about its normal.
    EXPECT_NEAR(parallelTranslationDragFactor(gap), 3.45, 0.02);
    EXPECT_NEAR(normalAxisRotationDragFactor(gap), 1.184, 0.003);
    s.near_wall = false;
    const World bulk(s);
    EXPECT_DOUBLE_EQ(bulk.translationalDiffusion_um2_s(),
                     translationalDiffusion_um2_s(2.35, 25.0, 0.890));
}

}  // namespace
}  // namespace microsteer::sim
