#include "microsteer/coils/CalibrationFit.h"

#include <gtest/gtest.h>

#include <random>

#include "RandomCoils.h"
#include "microsteer/coils/ActuationModel.h"

namespace microsteer::coils {
namespace {

// Rows as a Hall-probe session would give them: each coil driven independently in ±2 A,
// field measured with Gaussian noise of noise_mT per axis.
std::vector<CalibrationRow> synthetic(const ActuationMatrix_mT_per_A& m, int count, double noise_mT,
                                      std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> current(-2.0, 2.0);
    std::normal_distribution<double> noise(0.0, noise_mT);
    std::vector<CalibrationRow> rows;
    for (int n = 0; n < count; ++n) {
        CalibrationRow row;
        for (double& i : row.currents_A)
            i = current(rng);
        const Eigen::Vector3d b = m * testing::vec(row.currents_A);
        row.field_mT = FieldVector_mT{b.x() + noise(rng), b.y() + noise(rng), b.z() + noise(rng)};
        rows.push_back(row);
    }
    return rows;
}

ActuationMatrix_mT_per_A realisticMatrix(std::uint64_t seed) {
    // Helmholtz pairs with ±10 % gain spread and ±5 % cross-talk, as a real coil system.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> spread(-1.0, 1.0);
    ActuationMatrix_mT_per_A m = ActuationModel::idealHelmholtz(0.5).matrix();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 6; ++c)
            m(r, c) = m(r, c) != 0.0 ? m(r, c) * (1.0 + 0.1 * spread(rng)) : 0.025 * spread(rng);
    return m;
}

TEST(CalibrationFit, RecoversAKnownMatrixFromNoisyRows) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const ActuationMatrix_mT_per_A truth = realisticMatrix(seed);
        const double noise_mT = 0.005;  // a good Hall probe at ~1 mT
        const auto fit = fitActuationMatrix(synthetic(truth, 60, noise_mT, seed + 100));
        ASSERT_TRUE(fit.ok()) << fit.error().message;
        // Standard error of each entry ≈ noise / (sqrt(N) · rms current) = 0.005/(7.7·1.15)
        // ≈ 6e-4 mT/A; 5e-3 is ~8 standard errors, so this fails only if the fit is wrong.
        EXPECT_LT((fit->matrix_mT_per_A - truth).cwiseAbs().maxCoeff(), 5e-3) << seed;
        for (double r : fit->residual_rms_mT) {
            // RMS residual of a least-squares fit ≈ noise · sqrt((N-6)/N): within ±40 %.
            EXPECT_GT(r, 0.6 * noise_mT);
            EXPECT_LT(r, 1.4 * noise_mT);
        }
        EXPECT_EQ(fit->rows, 60u);
        EXPECT_LT(fit->condition_number, 2.0);
        EXPECT_GT(fit->field_rms_mT, 0.5);
    }
}

TEST(CalibrationFit, RefusesTooFewRows) {
    const auto fit = fitActuationMatrix(synthetic(realisticMatrix(1), 8, 0.005, 1));
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("only 8 measurement rows"), std::string::npos)
        << fit.error().message;
}

TEST(CalibrationFit, RefusesCurrentsThatDoNotSeparateTheCoils) {
    // Both coils of each pair always driven together: M is not identifiable.
    auto rows = synthetic(realisticMatrix(2), 40, 0.005, 2);
    for (CalibrationRow& row : rows) {
        row.currents_A[1] = row.currents_A[0];
        row.currents_A[3] = row.currents_A[2];
        row.currents_A[5] = row.currents_A[4];
    }
    const auto fit = fitActuationMatrix(rows);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("independently"), std::string::npos) << fit.error().message;
}

TEST(CalibrationFit, RefusesTooNoisyData) {
    // 0.3 mT noise on ~1.4 mT RMS fields: ~20 % residual, above the 5 % default.
    const auto fit = fitActuationMatrix(synthetic(realisticMatrix(3), 60, 0.3, 3));
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("residual"), std::string::npos) << fit.error().message;

    CalibrationFitOptions strict;
    strict.max_residual_mT = 0.001;  // absolute limit below the 0.005 mT noise
    const auto strict_fit = fitActuationMatrix(synthetic(realisticMatrix(3), 60, 0.005, 3), strict);
    ASSERT_FALSE(strict_fit.ok());
    EXPECT_NE(strict_fit.error().message.find("0.001 mT"), std::string::npos)
        << strict_fit.error().message;
}

TEST(CalibrationFit, RefusesAnIllConditionedCoilSystem) {
    ActuationMatrix_mT_per_A weak_z = realisticMatrix(4);
    weak_z.row(2) *= 0.002;  // z pair barely produces field: condition ~500
    const auto fit = fitActuationMatrix(synthetic(weak_z, 60, 1e-6, 4));
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("ill-conditioned"), std::string::npos)
        << fit.error().message;
}

TEST(CalibrationFit, RefusesNonFiniteRows) {
    auto rows = synthetic(realisticMatrix(5), 20, 0.005, 5);
    rows[6].field_mT.y = std::nan("");
    const auto fit = fitActuationMatrix(rows);
    ASSERT_FALSE(fit.ok());
    EXPECT_NE(fit.error().message.find("row 7"), std::string::npos) << fit.error().message;
}

}  // namespace
}  // namespace microsteer::coils
