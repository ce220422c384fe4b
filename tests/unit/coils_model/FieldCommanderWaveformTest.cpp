// FieldCommander::commandWaveform: a rotating field in coil terms for a device that renders it
// itself. The terms reproduce the field at every phase (through the frame and the model), and
// the limiter keeps every coil's peak over a whole turn within its limit without changing the
// field's shape, only its size.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "RandomCoils.h"
#include "microsteer/coils/FieldCommander.h"

namespace microsteer::coils {
namespace {

using testing::randomWellConditionedMatrix;
using testing::vec;

RotatingFieldWaveform rolling(double amplitude_mT, double f_Hz, double alpha_deg,
                              double gamma_deg = 90.0, double psi_deg = 90.0) {
    return RotatingFieldWaveform{amplitude_mT, f_Hz, alpha_deg * kPi / 180.0,
                                 gamma_deg * kPi / 180.0, psi_deg * kPi / 180.0};
}

TEST(FieldCommanderWaveform, TheTermsRenderTheRotatingFieldAtEveryPhase) {
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5), CurrentLimits{},
                             CameraToCoilFrame(30.0, true));
    const RotatingFieldWaveform w = rolling(0.8, 1.5, 40.0, 70.0, 60.0);  // a tilted cone
    const CommandedWaveform c = commander.commandWaveform(w, 0.0);
    EXPECT_EQ(c.waveform.frequency_Hz, 1.5);
    EXPECT_FALSE(c.now.limited);
    for (int i = 0; i < 16; ++i) {
        const double phase = 2.0 * kPi * i / 16.0;
        const FieldVector_mT want = rotatingField_mT(w, phase);
        const FieldVector_mT got =
            commander.frame().toLab(commander.model().fieldFor(c.waveform.at(phase)));
        EXPECT_NEAR(got.x, want.x, 1e-12) << i;
        EXPECT_NEAR(got.y, want.y, 1e-12) << i;
        EXPECT_NEAR(got.z, want.z, 1e-12) << i;
    }
}

TEST(FieldCommanderWaveform, NowIsTheWaveformAtTheGivenPhase) {
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5), CurrentLimits{});
    const RotatingFieldWaveform w = rolling(1.0, 2.0, 0.0);
    const CommandedWaveform c = commander.commandWaveform(w, 1.0);
    const FieldVector_mT want = rotatingField_mT(w, 1.0);
    EXPECT_NEAR(c.now.achieved_lab_mT.x, want.x, 1e-12);
    EXPECT_NEAR(c.now.achieved_lab_mT.y, want.y, 1e-12);
    EXPECT_NEAR(c.now.achieved_lab_mT.z, want.z, 1e-12);
    EXPECT_EQ(c.now.currents_A, c.waveform.at(1.0));
}

// A static limiter applied to one sample would let the waveform exceed the limit a quarter
// turn later; the peak over the whole turn is what must stay within it.
TEST(FieldCommanderWaveform, ThePeakOfEveryCoilOverATurnStaysWithinItsLimit) {
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> limit(0.2, 3.0);
    std::uniform_real_distribution<double> angle(-180.0, 180.0);
    std::uniform_real_distribution<double> amplitude(0.01, 20.0);
    std::uniform_real_distribution<double> cone(5.0, 90.0);
    for (int system = 0; system < 40; ++system) {
        CurrentLimits limits;
        for (double& l : limits.max_abs_A)
            l = limit(rng);
        const auto model = ActuationModel::fromMatrix(randomWellConditionedMatrix(rng));
        ASSERT_TRUE(model.ok());
        FieldCommander commander(*model, limits, CameraToCoilFrame(angle(rng), system % 2 == 1),
                                 CurrentEncoding::Milliamps);
        for (int n = 0; n < 100; ++n) {
            const RotatingFieldWaveform w =
                rolling(amplitude(rng), 1.0, angle(rng), angle(rng), cone(rng));
            const CommandedWaveform c = commander.commandWaveform(w, 0.0);
            double biggest_ratio = 0.0;
            for (std::size_t k = 0; k < kCoilCount; ++k) {
                ASSERT_LE(c.waveform.peak_A(k), limits.max_abs_A[k]) << k;
                biggest_ratio = std::max(biggest_ratio, c.waveform.peak_A(k) / limits.max_abs_A[k]);
                // Sampled finely, never above the limit either (the peak is exact).
                for (int i = 0; i < 64; ++i)
                    ASSERT_LE(std::abs(c.waveform.at(2.0 * kPi * i / 64.0)[k]),
                              limits.max_abs_A[k]);
                // On the wire's grid: whole milliamperes.
                ASSERT_NEAR(c.waveform.cos_A[k] * 1000.0, std::round(c.waveform.cos_A[k] * 1000.0),
                            1e-9);
            }
            ASSERT_LE(c.now.limit_scale, 1.0);
            ASSERT_EQ(c.now.limited, c.now.limit_scale < 1.0);
            if (c.now.limited) {
                // Limited: the worst coil sits at its limit (within the mA grid), so the factor
                // was the largest allowed, not some smaller safe one.
                ASSERT_GT(biggest_ratio, 0.98);
                // Same shape, smaller: the field at phase 0 points where the request did.
                const Eigen::Vector3d want = vec(rotatingField_mT(w, 0.0));
                const Eigen::Vector3d got =
                    vec(commander.frame().toLab(commander.model().fieldFor(c.waveform.at(0.0))));
                ASSERT_LE(testing::angleBetween_rad(want, got), 2e-2);
            }
        }
    }
}

TEST(FieldCommanderWaveform, ANonFiniteWaveformCommandsNothing) {
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5), CurrentLimits{});
    const CommandedWaveform c = commander.commandWaveform(rolling(NAN, 1.0, 0.0), 0.0);
    for (std::size_t k = 0; k < kCoilCount; ++k)
        EXPECT_EQ(c.waveform.peak_A(k), 0.0);
    EXPECT_EQ(c.now.limit_scale, 0.0);
}

}  // namespace
}  // namespace microsteer::coils
