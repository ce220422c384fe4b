// The part of the firmware between the peer's currents and the pins, on the host: duty and
// legs of the lab's H-bridges, which lab coil each channel is, the ACS712 reading.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "microsteer/amplifier/portable/HBridgeDrive.h"
#include "microsteer/amplifier/portable/LabBoardWiring.h"
#include "microsteer/coils/ProtocolV1.h"

namespace {

namespace portable = microsteer::amplifier::portable;
namespace v1 = microsteer::coils::v1;

TEST(HBridgeDrive, PositiveCurrentDrivesTheRLegNegativeTheLLegZeroNeither) {
    const auto pos = portable::hBridgeDriveFor(2.0, 5.0);  // duty 0.4 -> 102
    EXPECT_EQ(pos.pwm_r, 102);
    EXPECT_EQ(pos.pwm_l, 0);
    EXPECT_EQ(pos.direction, 1);
    const auto neg = portable::hBridgeDriveFor(-2.5, 5.0);  // duty -0.5 -> 127.5, truncated
    EXPECT_EQ(neg.pwm_r, 0);
    EXPECT_EQ(neg.pwm_l, 127);
    EXPECT_EQ(neg.direction, -1);
    const auto zero = portable::hBridgeDriveFor(0.0, 5.0);
    EXPECT_EQ(zero.pwm_r, 0);
    EXPECT_EQ(zero.pwm_l, 0);
    EXPECT_EQ(zero.direction, 1);  // as the lab's set*(0): its sensor reads positive
}

TEST(HBridgeDrive, DutyIsClampedToFullScaleAndNothingInvalidDrivesACoil) {
    EXPECT_EQ(portable::hBridgeDriveFor(12.0, 5.0).pwm_r, 255);
    EXPECT_EQ(portable::hBridgeDriveFor(-12.0, 5.0).pwm_l, 255);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const auto& d :
         {portable::hBridgeDriveFor(nan, 5.0), portable::hBridgeDriveFor(1.0, nan),
          portable::hBridgeDriveFor(1.0, 0.0), portable::hBridgeDriveFor(1.0, -5.0)}) {
        EXPECT_EQ(d.pwm_r, 0);
        EXPECT_EQ(d.pwm_l, 0);
    }
    EXPECT_EQ(portable::hBridgeDriveFor(inf, 5.0).pwm_r, 255);
}

TEST(HBridgeDrive, ThePwmNeverDeliversMoreThanTheCurrentAskedFor) {
    std::mt19937 rng(17003);
    std::uniform_real_distribution<double> current(-6.0, 6.0);
    std::uniform_real_distribution<double> scale(0.1, 6.0);
    for (int n = 0; n < 100000; ++n) {
        const double i = current(rng);
        const double fs = scale(rng);
        const auto d = portable::hBridgeDriveFor(i, fs);
        const int pwm = d.pwm_r - d.pwm_l;
        ASSERT_TRUE(d.pwm_r == 0 || d.pwm_l == 0);
        ASSERT_LE(std::abs(pwm) / 255.0 * fs, std::abs(i) + 1e-12);
        // and less than one PWM step below it, unless saturated
        if (std::abs(i) < fs) {
            ASSERT_GT(std::abs(pwm) / 255.0 * fs, std::abs(i) - fs / 255.0);
        }
        ASSERT_TRUE(pwm == 0 || (pwm > 0) == (i > 0));
    }
}

// main_new_arduino's setN(DC): constrain to [-1, 1], then analogWrite(abs(DC)*255) on PWMR for
// DC > 0, on PWML for DC < 0. Written here from its source, independently of hBridgeDriveFor.
struct LabLegs {
    int r;
    int l;
};
LabLegs labSet(float dc) {
    dc = dc < -1.0f ? -1.0f : (dc > 1.0f ? 1.0f : dc);
    if (dc > 0)
        return {static_cast<int>(std::fabs(dc) * 255), 0};
    if (dc < 0)
        return {0, static_cast<int>(std::fabs(dc) * 255)};
    return {0, 0};
}

TEST(LabBoardWiring, EveryLabCoilIsDrivenByExactlyOneChannel) {
    std::set<int> coils;
    for (std::size_t ch = 0; ch < 6; ++ch) {
        coils.insert(portable::labCoilFor(ch).number);
        EXPECT_EQ(std::abs(portable::labCoilFor(ch).duty_sign), 1);
    }
    EXPECT_EQ(coils, (std::set<int>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(portable::labCoilFor(6).duty_sign, 0);  // out of range drives nothing
}

// A uniform field in microsteer's model is the same current in both coils of a pair
// (ideal Helmholtz). The lab's firmware makes the same field with set1(By) set2(Bx) set3(-By)
// set4(-Bx) set5(Bz) set6(-Bz): each lab coil's legs must be what that code would put on them.
TEST(LabBoardWiring, AUniformFieldDrivesTheLabCoilsAsMainNewArduinosUniformMode) {
    std::mt19937 rng(17004);
    std::uniform_real_distribution<double> component(-1.0, 1.0);
    for (int n = 0; n < 20000; ++n) {
        // Duty values exactly representable in float, so the lab's float arithmetic agrees.
        const double bx = std::ldexp(std::round(std::ldexp(component(rng), 12)), -12);
        const double by = std::ldexp(std::round(std::ldexp(component(rng), 12)), -12);
        const double bz = std::ldexp(std::round(std::ldexp(component(rng), 12)), -12);
        const double channel_A[6] = {bx, bx, by, by, bz, bz};  // full scale 1 A: duty = current
        const float lab_duty[7] = {0,
                                   static_cast<float>(by),
                                   static_cast<float>(bx),
                                   static_cast<float>(-by),
                                   static_cast<float>(-bx),
                                   static_cast<float>(bz),
                                   static_cast<float>(-bz)};
        for (std::size_t ch = 0; ch < 6; ++ch) {
            const auto coil = portable::labCoilFor(ch);
            const auto d = portable::labBridgeDriveFor(ch, channel_A[ch], 1.0);
            const LabLegs lab = labSet(lab_duty[coil.number]);
            ASSERT_EQ(d.pwm_r, lab.r) << "channel " << ch << " lab coil " << int(coil.number);
            ASSERT_EQ(d.pwm_l, lab.l) << "channel " << ch << " lab coil " << int(coil.number);
        }
    }
}

TEST(LabBoardWiring, SensorReadingsComeBackInTheChannelsSign) {
    // -x coil driven with +1 A: the lab's duty is negative, its sensor reading negative.
    const auto d = portable::labBridgeDriveFor(1, 1.0, 5.0);
    EXPECT_EQ(d.direction, -1);
    const double lab_A = -1.0;
    EXPECT_DOUBLE_EQ(portable::channelCurrentFromLab(1, lab_A), 1.0);
    EXPECT_DOUBLE_EQ(portable::channelCurrentFromLab(0, lab_A), -1.0);
}

TEST(Acs712, ConvertsAsTheLabsReadCurrentFast) {
    // 2.52 V is zero, 185 mV per ampere, 4.93 V over 1023 counts; signed by the direction.
    const double counts_per_V = 1023.0 / 4.93;
    const auto sumFor = [&](double amps) {
        return static_cast<std::uint32_t>(std::lround(5 * (2.52 + 0.185 * amps) * counts_per_V));
    };
    const double step_A = 4.93 / 1023.0 / 0.185 / 5;  // one count in the sum of five
    EXPECT_NEAR(portable::acs712Current_A(sumFor(0.0), 5, 1), 0.0, step_A);
    EXPECT_NEAR(portable::acs712Current_A(sumFor(2.0), 5, 1), 2.0, step_A);
    EXPECT_NEAR(portable::acs712Current_A(sumFor(2.0), 5, -1), -2.0, step_A);
    EXPECT_EQ(portable::acs712Current_A(1234, 0, 1), 0.0);
}

TEST(NearestMilliamps, AgreesWithTheWireCodecsRounding) {
    std::mt19937 rng(17005);
    std::uniform_real_distribution<double> amps(-10.0, 10.0);
    for (int n = 0; n < 100000; ++n) {
        const double a = n % 2 == 0 ? amps(rng) : std::round(amps(rng) * 2000.0) / 2000.0;
        ASSERT_EQ(portable::nearestMilliamps(a), v1::toNearestMilliamps(a)) << a;
    }
    for (const double a : {0.0, 0.0005, -0.0005, 0.49999999999999994e-3, 1e12, -1e12,
                           std::numeric_limits<double>::quiet_NaN()})
        EXPECT_EQ(portable::nearestMilliamps(a), v1::toNearestMilliamps(a)) << a;
}

}  // namespace
