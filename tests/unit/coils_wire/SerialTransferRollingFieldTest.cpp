// A rotating field in the lab firmware's own rolling slots (SerialTransferRollingField): the
// commander's coil terms (frame rotation and mirror included) → the slots → the command bytes →
// the port of the firmware's loop() (amplifier::LabFirmware) at the board's own times → its coil
// duties → the field of the calibration, back in the lab frame. It must be the commanded field
// all round a turn (up to the board's phase offset, turning the same way); what the firmware
// cannot render exactly is refused with its reason.
#include <gtest/gtest.h>

#include <cmath>

#include "microsteer/amplifier/LabFirmware.h"
#include "microsteer/coils/FieldCommander.h"
#include "microsteer/coils/SerialTransferRollingField.h"
#include "microsteer/core/Angles.h"

namespace microsteer::coils::serialtransfer {
namespace {

using amplifier::LabFirmware;
using amplifier::LabFirmwareKind;

struct Case {
    RollingFirmware firmware{RollingFirmware::MainNewArduino};
    ActuationModel model = ActuationModel::idealHelmholtz(0.5);
    CameraToCoilFrame frame{0.0, false};
    double limit_A{2.0};
    double full_scale_A{5.0};
    RotatingFieldWaveform w{};
};

CoilCurrents_A filled(double v) {
    CoilCurrents_A c{};
    c.fill(v);
    return c;
}

CoilWaveform_A commanded(const Case& c) {
    CurrentLimits limits;
    limits.max_abs_A = filled(c.limit_A);
    FieldCommander commander(c.model, limits, c.frame, CurrentEncoding::Float32);
    return commander.commandWaveform(c.w, 0.0).waveform;
}

double angleBetween_deg(const FieldVector_mT& a, const FieldVector_mT& b) {
    const double dot = a.x * b.x + a.y * b.y + a.z * b.z;
    const double cx = a.y * b.z - a.z * b.y, cy = a.z * b.x - a.x * b.z, cz = a.x * b.y - a.y * b.x;
    return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / kPi;
}

// What the host asked for, in the lab frame, at its phase φ: the coil terms' own field.
FieldVector_mT askedAt(const Case& c, const CoilWaveform_A& w, double phase) {
    return c.frame.toLab(c.model.fieldFor(w.at(phase)));
}

// The phase of the asked waveform whose field points closest to `lab` (a fine scan).
double phaseOf(const Case& c, const CoilWaveform_A& w, const FieldVector_mT& lab) {
    double best = 0.0, best_angle = 1e9;
    for (int i = 0; i < 36000; ++i) {
        const double phase = 2.0 * kPi * i / 36000.0;
        const double a = angleBetween_deg(askedAt(c, w, phase), lab);
        if (a < best_angle) {
            best_angle = a;
            best = phase;
        }
    }
    return best;
}

struct TurnResult {
    double worst_deg{0.0};        // the duties before the PWM
    double worst_pwm_deg{0.0};    // the H-bridge's trunc(|duty| · 255)
    double worst_magnitude{0.0};  // |rendered| / |asked| − 1, duties
};

// The firmware plays the slots for one turn from the board time t0_s; each sample's field is
// compared with the asked one at φ0 + 2π f (t − t0), φ0 fitted on the first sample only: a
// field turning the wrong way (a mirror mapped wrongly) drifts off by up to 180°.
TurnResult playATurn(const Case& c, const CoilWaveform_A& w, const RollingFieldSlots& slots,
                     double t0_s) {
    const Layout layout =
        c.firmware == RollingFirmware::MainNewArduino ? Layout::standard() : Layout::main2();
    LabFirmware fw(c.firmware == RollingFirmware::MainNewArduino ? LabFirmwareKind::MainNewArduino
                                                                 : LabFirmwareKind::Main2);
    const std::vector<std::uint8_t> payload =
        encodeCommandPayload(layout, valuesForRollingField(slots));
    fw.receive(payload);
    const auto fieldOf = [&](bool pwm) {
        CoilCurrents_A i{};
        for (std::size_t k = 0; k < kCoilCount; ++k) {
            const FirmwareCoil& coil = kFirmwareCoils[k];
            const double duty = pwm ? fw.coils()[k].signedFraction() : fw.coils()[k].duty;
            i[coil.channel] = coil.sign * duty * c.full_scale_A;
        }
        return c.frame.toLab(c.model.fieldFor(i));
    };
    TurnResult r;
    const double period_s = 1.0 / std::abs(c.w.frequency_Hz);
    double phase0 = 0.0;
    for (int n = 0; n <= 48; ++n) {
        const double t = t0_s + period_s * n / 48.0;
        fw.loop(static_cast<float>(t));
        const FieldVector_mT exact = fieldOf(false);
        if (n == 0)
            phase0 = phaseOf(c, w, exact);
        const double phase = phase0 + 2.0 * kPi * w.frequency_Hz * (t - t0_s);
        const FieldVector_mT asked = askedAt(c, w, phase);
        r.worst_deg = std::max(r.worst_deg, angleBetween_deg(asked, exact));
        r.worst_pwm_deg = std::max(r.worst_pwm_deg, angleBetween_deg(asked, fieldOf(true)));
        const double ratio =
            std::hypot(exact.x, exact.y, exact.z) / std::hypot(asked.x, asked.y, asked.z);
        r.worst_magnitude = std::max(r.worst_magnitude, std::abs(ratio - 1.0));
    }
    return r;
}

RollingFieldFit fit(const Case& c, const CoilWaveform_A& w) {
    return fitRollingField(w, filled(c.full_scale_A), filled(c.limit_A), c.firmware);
}

void expectRenderedExactly(const Case& c) {
    const CoilWaveform_A w = commanded(c);
    const RollingFieldFit f = fit(c, w);
    ASSERT_EQ(f.refusal, RollingFieldRefusal::None) << describeRefusal(f, c.firmware);
    for (const double t0 : {0.0137, 873.25}) {  // the board's clock: just reset, and later
        const TurnResult r = playATurn(c, w, f.slots, t0);
        // The firmware's phase is float32 ω · t: one ulp of t at the end of the turn, times ω,
        // plus one ulp of ωt (0.18° at 873 s and 3 Hz: the board's own jitter, not ours).
        const float t_end = static_cast<float>(t0 + 1.0 / std::abs(c.w.frequency_Hz));
        const float omega_t = static_cast<float>(2.0 * kPi * std::abs(c.w.frequency_Hz)) * t_end;
        const double float_phase_rad =
            2.0 * kPi * std::abs(c.w.frequency_Hz) * (std::nextafter(t_end, 1e9f) - t_end) +
            (std::nextafter(omega_t, 1e9f) - omega_t);
        EXPECT_LT(r.worst_deg, 0.05 + float_phase_rad * 180.0 / kPi) << "t0 " << t0;
        EXPECT_LT(r.worst_magnitude, 1e-3) << "t0 " << t0;
        EXPECT_LT(r.worst_pwm_deg, 2.0) << "t0 " << t0;
    }
}

TEST(SerialTransferRollingField, MainNewRollsTheCommandedFieldThroughARotatedMirroredFrame) {
    Case c;
    c.frame = CameraToCoilFrame(30.0, true);
    c.w = {1.5, 2.5, 40.0 * kPi / 180.0, kPi / 2.0, kPi / 2.0};
    expectRenderedExactly(c);
    c.frame = CameraToCoilFrame(-75.0, false);
    expectRenderedExactly(c);
}

TEST(SerialTransferRollingField, MainNewRendersAConeTurningBackwardsThroughAMirror) {
    Case c;
    c.frame = CameraToCoilFrame(110.0, true);
    c.w = {1.2, -1.5, 200.0 * kPi / 180.0, 70.0 * kPi / 180.0, 60.0 * kPi / 180.0};
    expectRenderedExactly(c);
    c.w.psi_rad = 120.0 * kPi / 180.0;  // the bias against the sense: the other axis
    expectRenderedExactly(c);
}

TEST(SerialTransferRollingField, MainNewSpinsAboutTheVerticalWithoutACone) {
    Case c;
    c.frame = CameraToCoilFrame(15.0, true);
    c.w = {1.0, 3.0, 0.0, 0.0, kPi / 2.0};
    expectRenderedExactly(c);
}

TEST(SerialTransferRollingField, Main2RendersOnlyItsFullScaleAmplitude) {
    Case c;
    c.firmware = RollingFirmware::Main2;
    c.frame = CameraToCoilFrame(-40.0, true);
    c.limit_A = 2.0;
    c.full_scale_A = 2.0;  // the limit is the full scale, and the field asks more: duty 1
    c.w = {3.0, 1.5, 10.0 * kPi / 180.0, kPi / 2.0, kPi / 2.0};
    expectRenderedExactly(c);

    c.full_scale_A = 5.0;  // the same field at 2 A of 5 A: main2 would render 5 A
    const RollingFieldFit f = fit(c, commanded(c));
    EXPECT_EQ(f.refusal, RollingFieldRefusal::FixedAmplitude);
    EXPECT_NEAR(f.detail, 0.4, 1e-6);
    EXPECT_NE(describeRefusal(f, c.firmware).find("amplitude 1"), std::string::npos);
}

TEST(SerialTransferRollingField, PerAxisGainsThatDifferMakeAnEllipseAndAreRefused) {
    Case c;
    ActuationMatrix_mT_per_A m = ActuationMatrix_mT_per_A::Zero();
    m(0, 0) = m(0, 1) = 0.5;
    m(1, 2) = m(1, 3) = 0.4;  // y weaker: a circle in mT needs more duty on y
    m(2, 4) = m(2, 5) = 0.5;
    c.model = ActuationModel::fromMatrix(m, "test").value();
    c.w = {1.5, 2.0, 30.0 * kPi / 180.0, kPi / 2.0, kPi / 2.0};
    const RollingFieldFit f = fit(c, commanded(c));
    EXPECT_EQ(f.refusal, RollingFieldRefusal::NotACircle);
    EXPECT_NE(describeRefusal(f, c.firmware).find("ellipse"), std::string::npos);
    // About y only the x and z pairs turn: their gains agree, and the firmware can render it.
    c.w.alpha_rad = kPi / 2.0;
    expectRenderedExactly(c);
}

TEST(SerialTransferRollingField, UnequalPairsBiasesOffTheAxisAndStillFieldsAreRefused) {
    Case c;
    ActuationMatrix_mT_per_A m = ActuationMatrix_mT_per_A::Zero();
    m(0, 0) = 0.6;
    m(0, 1) = 0.4;  // the pair splits its current unequally
    m(1, 2) = m(1, 3) = 0.5;
    m(2, 4) = m(2, 5) = 0.5;
    c.model = ActuationModel::fromMatrix(m, "test").value();
    c.w = {1.5, 2.0, kPi / 2.0, kPi / 2.0, kPi / 2.0};  // about y: x and z turn
    EXPECT_EQ(fit(c, commanded(c)).refusal, RollingFieldRefusal::UnequalPair);
    c.w.alpha_rad = 0.0;  // about x: that pair carries nothing, and the rest can be rendered
    EXPECT_EQ(fit(c, commanded(c)).refusal, RollingFieldRefusal::None);

    CoilWaveform_A across;  // turning in the xy plane with a bias along x
    across.frequency_Hz = 1.0;
    across.cos_A = {1.0, 1.0, 0.0, 0.0, 0.0, 0.0};
    across.sin_A = {0.0, 0.0, 1.0, 1.0, 0.0, 0.0};
    across.bias_A = {0.3, 0.3, 0.0, 0.0, 0.0, 0.0};
    Case ideal;
    EXPECT_EQ(fit(ideal, across).refusal, RollingFieldRefusal::BiasAcrossTheAxis);
    across.bias_A = {0.0, 0.0, 0.0, 0.0, 0.3, 0.3};  // along z, the axis: a cone
    EXPECT_EQ(fit(ideal, across).refusal, RollingFieldRefusal::ConeAboutVertical);
    across.bias_A = {};
    across.frequency_Hz = 0.0;
    EXPECT_EQ(fit(ideal, across).refusal, RollingFieldRefusal::StaticField);
}

TEST(SerialTransferRollingField, NeverAsksTheFirmwareForMoreThanTheLimit) {
    Case c;
    c.w = {1.5, 2.0, 0.3, kPi / 2.0, kPi / 2.0};
    const CoilWaveform_A w = commanded(c);  // within 2 A per coil
    EXPECT_EQ(fit(c, w).refusal, RollingFieldRefusal::None);
    c.limit_A = 1.0;  // a driver whose limit is below the terms it is handed
    const RollingFieldFit f = fit(c, w);
    EXPECT_EQ(f.refusal, RollingFieldRefusal::AboveLimit);
    EXPECT_GT(f.detail, 1.0);
}

TEST(SerialTransferRollingField, ZeroIsEveryRollingSlotAtZero) {
    const RollingFieldFit f = fitRollingField(CoilWaveform_A{}, filled(5.0), filled(2.0),
                                              RollingFirmware::MainNewArduino);
    ASSERT_EQ(f.refusal, RollingFieldRefusal::None);
    for (const float v : valuesForRollingField(f.slots))
        EXPECT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace microsteer::coils::serialtransfer
