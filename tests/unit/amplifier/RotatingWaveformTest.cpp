// The rotating-field generator the amplifier renders SET_WAVEFORM with (amplifier/portable):
// the exact integer peak check, the exact phase accumulator, phase continuity across waveforms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "microsteer/amplifier/portable/RotatingWaveform.h"

namespace {

namespace portable = microsteer::amplifier::portable;
constexpr double kTwoPi = 6.283185307179586;

portable::Waveform oneCoil(std::int32_t f_mHz, portable::WaveformTerms terms) {
    portable::Waveform w{};
    w.frequency_mHz = f_mHz;
    w.coil[0] = terms;
    return w;
}

TEST(PortableWaveformPeak, IsExactAtTheBoundary) {
    // |bias| + sqrt(cos² + sin²): 0 + 5000.
    EXPECT_TRUE(portable::waveformPeakWithin({0, 3000, 4000}, 5000));
    EXPECT_FALSE(portable::waveformPeakWithin({0, 3000, 4000}, 4999));
    EXPECT_TRUE(portable::waveformPeakWithin({0, -3000, -4000}, 5000));
    // 1000 + 5000 exactly, with a negative bias.
    EXPECT_TRUE(portable::waveformPeakWithin({-1000, 3000, -4000}, 6000));
    EXPECT_FALSE(portable::waveformPeakWithin({-1000, 3000, -4000}, 5999));
    // A bias alone, and a bias beyond the limit whatever the rest.
    EXPECT_TRUE(portable::waveformPeakWithin({2000, 0, 0}, 2000));
    EXPECT_FALSE(portable::waveformPeakWithin({2001, 0, 0}, 2000));
    // The sum of the two amplitudes (4000 + 3000 = 7000) would refuse this; the true peak is 5000.
    EXPECT_TRUE(portable::waveformPeakWithin({0, 4000, 3000}, 5000));
    // A negative limit refuses even zero; the extremes of int32 neither overflow nor pass.
    EXPECT_FALSE(portable::waveformPeakWithin({0, 0, 0}, -1));
    constexpr std::int32_t lo = std::numeric_limits<std::int32_t>::min();
    constexpr std::int32_t hi = std::numeric_limits<std::int32_t>::max();
    EXPECT_FALSE(portable::waveformPeakWithin({lo, 0, 0}, hi));
    EXPECT_FALSE(portable::waveformPeakWithin({0, lo, lo}, hi));
    EXPECT_TRUE(portable::waveformPeakWithin({0, hi, 0}, hi));
}

TEST(PortableWaveformPeak, AgreesWithTheSampledPeakOnRandomTerms) {
    std::mt19937 rng(7);
    std::uniform_int_distribution<std::int32_t> term(-8388607, 8388607);
    for (int n = 0; n < 2000; ++n) {
        const portable::WaveformTerms t{term(rng) / 4, term(rng), term(rng)};
        const double peak =
            std::abs(double(t.bias_mA)) + std::hypot(double(t.cos_mA), double(t.sin_mA));
        const auto at_ceiling = static_cast<std::int32_t>(std::ceil(peak));
        ASSERT_TRUE(portable::waveformPeakWithin(t, at_ceiling)) << n;
        ASSERT_FALSE(portable::waveformPeakWithin(t, at_ceiling - 1)) << n;
        // What the generator renders over a turn never exceeds that peak (beyond rounding).
        portable::WaveformGenerator g;
        g.play(oneCoil(1000, t));
        double max_mA = 0.0;
        for (int k = 0; k < 360; ++k) {
            g.advance(k == 0 ? 0 : 2778);  // 1 Hz: 360 samples a turn
            max_mA = std::max(max_mA, std::abs(g.current_A(0) * 1000.0));
        }
        ASSERT_LE(max_mA, peak * (1.0 + 1e-12)) << n;
        ASSERT_GE(max_mA, peak * std::cos(kTwoPi / 360.0)) << n;  // samples 1° apart
    }
}

TEST(PortableWaveformGenerator, ThePhaseIsAnExactIntegralOfTheFrequency) {
    portable::WaveformGenerator g;
    const portable::WaveformTerms t{100, 2000, -1500};
    g.play(oneCoil(1234, t));  // 1.234 Hz
    g.advance(5000);           // the first update after a start renders phase 0
    EXPECT_EQ(g.phaseUnits(), 0);
    EXPECT_NEAR(g.current_A(0), 0.1 + 2.0, 1e-12);
    for (int n = 1; n <= 20000; ++n) {  // 20 s in 1 ms updates
        g.advance(1000);
        const std::int64_t expected = (std::int64_t{1234} * 1000 * n) % 1000000000;
        ASSERT_EQ(g.phaseUnits(), expected) << n;
        const double theta = kTwoPi * 1.234 * (n / 1000.0);
        ASSERT_NEAR(g.current_A(0), 0.1 + 2.0 * std::cos(theta) - 1.5 * std::sin(theta), 1e-9);
    }
}

TEST(PortableWaveformGenerator, ANegativeFrequencyTurnsTheOtherWay) {
    portable::WaveformGenerator g;
    g.play(oneCoil(-250, {0, 0, 1000}));
    g.advance(0);
    g.advance(1000);  // -0.25 Hz for 1 ms: a quarter of a millionth of a turn back
    EXPECT_EQ(g.phaseUnits(), 1000000000 - 250000);
    EXPECT_LT(g.current_A(0), 0.0);  // sin of a small negative angle
    g.advance(-5000);                // time never goes back: nothing moves
    EXPECT_EQ(g.phaseUnits(), 1000000000 - 250000);
}

TEST(PortableWaveformGenerator, ANewWaveformContinuesThePhaseAStartBeginsAtZero) {
    portable::WaveformGenerator g;
    g.play(oneCoil(2000, {0, 1000, 0}));
    g.advance(0);
    for (int n = 0; n < 125; ++n)
        g.advance(1000);  // 125 ms at 2 Hz: a quarter turn
    ASSERT_EQ(g.phaseUnits(), 250000000);
    g.play(oneCoil(4000, {0, 0, 1000}));  // new frequency and terms, same phase
    g.advance(1000);
    EXPECT_EQ(g.phaseUnits(), 250000000 + 4000 * 1000);
    g.stop();
    EXPECT_FALSE(g.playing());
    g.play(oneCoil(4000, {0, 1000, 0}));
    g.advance(1000);
    EXPECT_EQ(g.phaseUnits(), 0);
    EXPECT_DOUBLE_EQ(g.current_A(0), 1.0);
}

TEST(PortableWaveformGenerator, AStepOfMoreThanATurnWrapsWholeTurnsEitherWay) {
    portable::WaveformGenerator g;
    g.play(oneCoil(100000, {0, 1000, 0}));  // 100 Hz
    g.advance(0);
    g.advance(12500);  // 1.25 turns
    EXPECT_EQ(g.phaseUnits(), 250000000);
    g.advance(20000);  // 2 turns
    EXPECT_EQ(g.phaseUnits(), 250000000);
    g.advance(std::int64_t{1} << 40);  // beyond the longest step: as 1000 s, whole turns
    EXPECT_EQ(g.phaseUnits(), 250000000);
    g.play(oneCoil(-100000, {0, 1000, 0}));
    g.advance(13500);  // -1.35 turns from 0.25
    EXPECT_EQ(g.phaseUnits(), 900000000);
    g.play(oneCoil(2147483647, {0, 1000, 0}));  // the largest frequency for the longest step
    g.advance(std::int64_t{1} << 40);
    EXPECT_GE(g.phaseUnits(), 0);
    EXPECT_LT(g.phaseUnits(), 1000000000);
}

}  // namespace
