#include "microsteer/core/RotatingField.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace microsteer {
namespace {

double norm(const FieldVector_mT& b) {
    return std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
}
double dot(const FieldVector_mT& a, const FieldVector_mT& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
FieldVector_mT cross(const FieldVector_mT& a, const FieldVector_mT& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// The lab firmware's rolling block (main_new_arduino.ino) at amplitude 1, written out
// independently of ours: the rotating part plus cot(psi) along the axis, over (1 + cot psi).
FieldVector_mT firmwareDirection(double alpha, double gamma, double psi, double wt) {
    const double bx =
        -(std::cos(alpha) * std::cos(gamma) * std::cos(wt)) + std::sin(alpha) * std::sin(wt);
    const double by =
        -(std::sin(alpha) * std::cos(gamma) * std::cos(wt)) - std::cos(alpha) * std::sin(wt);
    const double bz = std::sin(gamma) * std::cos(wt);
    double c = 0, px = 0, py = 0, pz = 0;
    if (psi < kPi / 2) {
        c = 1 / std::tan(psi);
        px = c * std::cos(alpha) * std::sin(gamma);
        py = std::tan(alpha) * px;
        pz = px * (1 / std::cos(alpha)) * (1 / std::tan(gamma));
    }
    const FieldVector_mT b{(bx + px) / (1 + c), (by + py) / (1 + c), (bz + pz) / (1 + c)};
    const double n = norm(b);
    return {b.x / n, b.y / n, b.z / n};
}

TEST(RotatingField, PointsWhereTheLabFirmwarePointsForEveryParameter) {
    for (double alpha : {0.3, 1.2, 2.5, -2.0}) {
        for (double gamma : {0.4, 1.0, kPi / 2 - 0.01}) {
            for (double psi : {0.5, 1.1, kPi / 2}) {
                for (double wt : {0.0, 0.7, 2.9, 4.4}) {
                    const RotatingFieldWaveform w{2.5, 3.0, alpha, gamma, psi};
                    const FieldVector_mT ours = rotatingField_mT(w, wt);
                    const FieldVector_mT theirs = firmwareDirection(alpha, gamma, psi, wt);
                    EXPECT_NEAR(norm(ours), 2.5, 1e-12);
                    EXPECT_NEAR(dot(ours, theirs) / norm(ours), 1.0, 1e-9)
                        << alpha << " " << gamma << " " << psi << " " << wt;
                }
            }
        }
    }
}

TEST(RotatingField, TurnsRightHandedAboutItsAxisOnAConeOfHalfAnglePsi) {
    const RotatingFieldWaveform w{1.0, 1.0, degToRad(30), degToRad(60), degToRad(70)};
    const FieldVector_mT n = rotationAxis(w);
    EXPECT_NEAR(norm(n), 1.0, 1e-12);
    for (double phase = 0; phase < 6.0; phase += 0.5) {
        const FieldVector_mT b0 = rotatingField_mT(w, phase);
        const FieldVector_mT b1 = rotatingField_mT(w, phase + 0.01);
        EXPECT_NEAR(std::acos(dot(b0, n)), degToRad(70), 1e-9);
        EXPECT_GT(dot(cross(b0, b1), n), 0.0);  // counter-clockwise seen from the axis' tip
    }
}

TEST(RotatingField, GammaNinetyRollsPerpendicularToTheAxisAndGammaZeroSpinsAboutZ) {
    const RotatingFieldWaveform rolling{1.0, 1.0, 0.0, kPi / 2, kPi / 2};
    const FieldVector_mT n = rotationAxis(rolling);
    EXPECT_NEAR(n.x, 1.0, 1e-12);
    EXPECT_NEAR(n.z, 0.0, 1e-12);
    // alpha = 0: the axis is +x and a bead on the floor rolls towards -y.
    EXPECT_NEAR(rollingHeading_rad(0.0), -kPi / 2, 1e-12);
    EXPECT_NEAR(alphaForRollingHeading_rad(rollingHeading_rad(1.0)), 1.0, 1e-12);
    const RotatingFieldWaveform spinning{1.0, 1.0, 0.7, 0.0, kPi / 2};
    for (double phase = 0; phase < 6.0; phase += 0.7)
        EXPECT_NEAR(rotatingField_mT(spinning, phase).z, 0.0, 1e-12);
}

TEST(RotatingFieldGenerator, AccumulatesPhaseAtTheFrequency) {
    RotatingFieldGenerator g;
    g.setTarget({1.0, 2.0, 0.0, kPi / 2, kPi / 2});
    g.sample(0.0);
    g.sample(0.1);
    EXPECT_NEAR(g.phase_rad(), std::remainder(2 * kPi * 2.0 * 0.1, 2 * kPi), 1e-12);
}

TEST(RotatingFieldGenerator, NeverJumpsWhenFrequencyAlphaOrAmplitudeChange) {
    const RotatingFieldRates rates{};
    RotatingFieldGenerator g(rates);
    const double dt = 0.001;
    double largest_step = 0.0;
    double largest_amplitude = 0.0;
    double largest_frequency = 0.0;
    FieldVector_mT previous = g.sample(0.0);
    // Every 0.25 s a new, very different target: frequency, heading, tilt, cone, amplitude.
    const RotatingFieldWaveform targets[] = {
        {2.0, 1.5, 0.0, kPi / 2, kPi / 2},  {3.0, 8.0, kPi, kPi / 2, kPi / 2},
        {0.5, 0.2, -kPi / 2, 0.3, kPi / 2}, {3.0, 12.0, 2.0, kPi / 2, 0.4},
        {1.0, 4.0, -2.9, kPi / 2, kPi / 2}, {0.0, 6.0, 0.0, kPi / 2, kPi / 2},
        {2.5, 0.5, 3.1, kPi / 2, kPi / 2},  {2.5, 9.0, -3.1, 0.0, 1.0},
    };
    int step = 0;
    for (const RotatingFieldWaveform& w : targets) {
        g.setTarget(w);
        largest_amplitude = std::max(largest_amplitude, w.amplitude_mT);
        largest_frequency = std::max(largest_frequency, w.frequency_Hz);
        for (int i = 0; i < 250; ++i) {
            ++step;
            const FieldVector_mT b = g.sample(step * dt);
            const FieldVector_mT d{b.x - previous.x, b.y - previous.y, b.z - previous.z};
            largest_step = std::max(largest_step, norm(d));
            previous = b;
        }
    }
    const double bound =
        largest_amplitude * (2 * kPi * largest_frequency + 3 * rates.max_turn_rate_rad_s) * dt +
        rates.max_amplitude_rate_mT_s * dt;
    EXPECT_LE(largest_step, bound * 1.01);
    // Sanity: an unguarded renderer jumps by up to twice the amplitude at such changes.
    EXPECT_LT(largest_step, 0.5);
}

TEST(RotatingFieldGenerator, StartsFromZeroAndReachesTheTarget) {
    RotatingFieldGenerator g;
    g.setTarget({2.0, 1.0, 1.0, kPi / 2, kPi / 2});
    EXPECT_NEAR(norm(g.sample(0.0)), 0.0, 1e-12);
    FieldVector_mT b{};
    for (int i = 1; i <= 1000; ++i)
        b = g.sample(i * 0.001);
    EXPECT_NEAR(norm(b), 2.0, 1e-9);
    EXPECT_EQ(g.rendered().alpha_rad, 1.0);
    g.reset();
    EXPECT_NEAR(norm(g.sample(2.0)), 0.0, 1e-12);
}

TEST(RotatingFieldGenerator, IgnoresANonFiniteTarget) {
    RotatingFieldGenerator g;
    g.setTarget({1.0, 1.0, 0.0, kPi / 2, kPi / 2});
    g.setTarget({std::nan(""), 1.0, 0.0, kPi / 2, kPi / 2});
    EXPECT_EQ(g.target().amplitude_mT, 1.0);
}

}  // namespace
}  // namespace microsteer
