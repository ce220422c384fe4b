#include "microsteer/coils/SerialTransferRollingField.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

// Line numbers: main_new = main_new_arduino.ino, main2 = main2.ino (as in LabFirmware.cpp).

namespace microsteer::coils::serialtransfer {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kPiFloat = 3.1415926535897932384626433832795f;  // the firmware's #define PI
// What the firmware's float32 arithmetic may add to a peak, relative: far below its 8-bit PWM,
// which truncates toward zero.
constexpr double kFloatRounding = 1e-6;
// A cone bias of this duty or more cannot be written as cot(psi) / (1 + cot(psi)) sensibly.
constexpr double kMaxConeBias = 0.999;

DutyVector sub(DutyVector a, DutyVector b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
DutyVector scaled(DutyVector a, double s) {
    return {a.x * s, a.y * s, a.z * s};
}
double dot(DutyVector a, DutyVector b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
DutyVector cross(DutyVector a, DutyVector b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double norm(DutyVector a) {
    return std::sqrt(dot(a, a));
}
double component(DutyVector a, std::size_t axis) {
    return axis == 0 ? a.x : (axis == 1 ? a.y : a.z);
}

float towardZero(double v) {
    float f = static_cast<float>(v);
    if (std::abs(static_cast<double>(f)) > std::abs(v))
        f = std::nextafter(f, 0.0f);
    return f;
}

// The waveform per axis in duties: the mean of the pair's two channels (+x, -x; +y, -y; +z,
// -z: both coils of a pair add along their axis), and how far the two differ.
struct DutyTerms {
    DutyVector bias, cos_part, sin_part;
    double pair_mismatch{0.0};
    bool finite{true};
};

DutyTerms dutyTerms(const CoilWaveform_A& w, const CoilCurrents_A& full_scale_A) {
    DutyTerms d;
    const auto axis = [&](const CoilCurrents_A& term, std::size_t a) {
        const double plus = term[2 * a] / full_scale_A[2 * a];
        const double minus = term[2 * a + 1] / full_scale_A[2 * a + 1];
        d.finite = d.finite && std::isfinite(plus) && std::isfinite(minus);
        d.pair_mismatch = std::max(d.pair_mismatch, std::abs(plus - minus));
        return (plus + minus) / 2.0;
    };
    const auto vector = [&](const CoilCurrents_A& term) {
        return DutyVector{axis(term, 0), axis(term, 1), axis(term, 2)};
    };
    d.bias = vector(w.bias_A);
    d.cos_part = vector(w.cos_A);
    d.sin_part = vector(w.sin_A);
    return d;
}

RollingFieldFit refused(RollingFieldRefusal why, double detail) {
    RollingFieldFit fit;
    fit.refusal = why;
    fit.detail = detail;
    return fit;
}

// How far the firmware's rendering is from the asked duty field, up to the phase (relative to
// the field's size): the same bias, and a circle of the same radius, plane, sense and rate.
double renderingError(const RenderedDutyField& r, const DutyTerms& asked, double frequency_Hz) {
    const double amplitude = (norm(asked.cos_part) + norm(asked.sin_part)) / 2.0;
    const double size = std::max(amplitude, norm(asked.bias));
    double error = norm(sub(r.bias, asked.bias)) / size;
    if (amplitude == 0.0)
        return std::max(error, (norm(r.cos_part) + norm(r.sin_part)) / size);
    const DutyVector uv = cross(asked.cos_part, asked.sin_part);
    const DutyVector sense = scaled(uv, (frequency_Hz > 0.0 ? 1.0 : -1.0) / norm(uv));
    const DutyVector rendered_uv = cross(r.cos_part, r.sin_part);
    const double rendered_norm = norm(rendered_uv);
    error = std::max(error, std::abs(norm(r.cos_part) - amplitude) / amplitude);
    error = std::max(error, std::abs(norm(r.sin_part) - amplitude) / amplitude);
    error = std::max(error, std::abs(dot(r.cos_part, r.sin_part)) / (amplitude * amplitude));
    error = std::max(error, rendered_norm > 0.0
                                ? norm(sub(scaled(rendered_uv, 1.0 / rendered_norm), sense))
                                : 1.0);
    return std::max(error, std::abs(r.frequency_Hz - std::abs(frequency_Hz)) /
                               std::max(std::abs(frequency_Hz), 1e-30));
}

// Whether the firmware's rendering of `fit.slots` is the requested duty field (up to its
// phase) and within every coil's limit; the refusal otherwise.
RollingFieldFit verified(RollingFieldFit fit, const DutyTerms& asked, double frequency_Hz,
                         const CoilCurrents_A& full_scale_A, const CoilCurrents_A& limit_A,
                         RollingFirmware firmware) {
    const RenderedDutyField r = renderedDutyField(fit.slots, firmware);
    if (!r.finite)
        return refused(RollingFieldRefusal::ConeAboutVertical, fit.slots.gamma_rad);
    if (const double e = renderingError(r, asked, frequency_Hz); e > kRollingFieldTolerance)
        return refused(RollingFieldRefusal::NotACircle, e);
    for (std::size_t a = 0; a < 3; ++a) {
        const double peak_duty = std::abs(component(r.bias, a)) +
                                 std::hypot(component(r.cos_part, a), component(r.sin_part, a));
        for (std::size_t ch = 2 * a; ch < 2 * a + 2; ++ch) {
            const double peak_A = peak_duty * full_scale_A[ch];
            if (peak_A > limit_A[ch] * (1.0 + kFloatRounding))
                return refused(RollingFieldRefusal::AboveLimit, peak_A / limit_A[ch]);
        }
    }
    return fit;
}

}  // namespace

RenderedDutyField renderedDutyField(const RollingFieldSlots& s, RollingFirmware firmware) {
    RenderedDutyField r;
    const DutyVector uniform{s.bx, s.by, s.bz};
    if (s.frequency_Hz == 0.0f) {  // omega == 0: no rolling field (main_new line 582)
        r.bias = uniform;
        return r;
    }
    if (norm(uniform) != 0.0) {
        r.finite = false;  // renormalised to the larger magnitude (lines 655-664): not affine
        return r;
    }
    const double amplitude = firmware == RollingFirmware::MainNewArduino ? s.amplitude : 1.0;
    const double ca = std::cos(s.alpha_rad), sa = std::sin(s.alpha_rad);
    const double cg = std::cos(s.gamma_rad), sg = std::sin(s.gamma_rad);
    double c = 0.0;
    DutyVector per{};
    if (s.psi_rad < kPiFloat / 2) {  // main_new lines 609-621, main2 lines 394-405
        c = 1.0 / std::tan(static_cast<double>(s.psi_rad));
        per.x = c * ca * sg;
        per.y = std::tan(static_cast<double>(s.alpha_rad)) * per.x;
        per.z = per.x * (1.0 / ca) * (1.0 / std::tan(static_cast<double>(s.gamma_rad)));
    }
    const double sense = s.frequency_Hz > 0.0f ? 1.0 : -1.0;  // ωt = −|ω|t turns e2 round
    r.bias = scaled(per, 1.0 / (1.0 + c));
    r.cos_part = scaled(DutyVector{-ca * cg, -sa * cg, sg}, amplitude / (1.0 + c));
    r.sin_part = scaled(DutyVector{sa, -ca, 0.0}, sense * amplitude / (1.0 + c));
    r.frequency_Hz = std::abs(static_cast<double>(s.frequency_Hz));
    for (const DutyVector& v : {r.bias, r.cos_part, r.sin_part})
        r.finite = r.finite && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    return r;
}

RollingFieldFit fitRollingField(const CoilWaveform_A& w, const CoilCurrents_A& full_scale_A,
                                const CoilCurrents_A& limit_A, RollingFirmware firmware) {
    const DutyTerms d = dutyTerms(w, full_scale_A);
    if (!d.finite || !std::isfinite(w.frequency_Hz))
        return refused(RollingFieldRefusal::NotFinite, 0.0);
    const double amplitude = (norm(d.cos_part) + norm(d.sin_part)) / 2.0;
    const double scale = std::max(amplitude, norm(d.bias));
    if (scale == 0.0)
        return RollingFieldFit{};  // all slots 0: no field, exactly
    if (d.pair_mismatch > kRollingFieldTolerance * scale)
        return refused(RollingFieldRefusal::UnequalPair, d.pair_mismatch / scale);
    RollingFieldFit fit;
    if (amplitude <= kRollingFieldTolerance * scale) {
        // No rotating part: the uniform slots alone, f = 0, which the firmware renders as is.
        fit.slots.bx = towardZero(d.bias.x);
        fit.slots.by = towardZero(d.bias.y);
        fit.slots.bz = towardZero(d.bias.z);
        return verified(fit, d, 0.0, full_scale_A, limit_A, firmware);
    }
    if (w.frequency_Hz == 0.0)
        return refused(RollingFieldRefusal::StaticField, amplitude);
    const double unequal = std::abs(norm(d.cos_part) - norm(d.sin_part)) / amplitude;
    const double skew = std::abs(dot(d.cos_part, d.sin_part)) / (amplitude * amplitude);
    if (std::max(unequal, skew) > kRollingFieldTolerance)
        return refused(RollingFieldRefusal::NotACircle, std::max(unequal, skew));
    // The rotation's sense: from u toward v when f > 0 (a mirrored frame arrives here already
    // as v's sign, so the firmware's axis follows it).
    const DutyVector uv = cross(d.cos_part, d.sin_part);
    DutyVector axis = scaled(uv, (w.frequency_Hz > 0.0 ? 1.0 : -1.0) / norm(uv));
    double frequency_Hz = std::abs(w.frequency_Hz);
    double beta = dot(d.bias, axis);
    const double across = norm(sub(d.bias, scaled(axis, beta)));
    if (across > kRollingFieldTolerance * amplitude)
        return refused(RollingFieldRefusal::BiasAcrossTheAxis, across / amplitude);
    if (beta < 0.0) {  // bias against the sense: the other axis, turned the other way
        axis = scaled(axis, -1.0);
        frequency_Hz = -frequency_Hz;
        beta = -beta;
    }
    if (beta <= kRollingFieldTolerance * amplitude)
        beta = 0.0;
    if (beta >= kMaxConeBias)
        return refused(RollingFieldRefusal::BiasTooLarge, beta);
    // The firmware's cone: (A e + c n) / (1 + c) with c = cot(psi): c / (1 + c) = beta and
    // A / (1 + c) = amplitude. psi = pi/2 (as the firmware's float) is no cone at all.
    const double firmware_amplitude = amplitude / (1.0 - beta);
    if (firmware == RollingFirmware::Main2 &&
        std::abs(firmware_amplitude - 1.0) > kRollingFieldTolerance)
        return refused(RollingFieldRefusal::FixedAmplitude, firmware_amplitude);
    fit.slots.amplitude =
        firmware == RollingFirmware::MainNewArduino ? towardZero(firmware_amplitude) : 0.0f;
    fit.slots.alpha_rad = static_cast<float>(std::atan2(axis.y, axis.x));
    fit.slots.gamma_rad = static_cast<float>(std::acos(std::clamp(axis.z, -1.0, 1.0)));
    fit.slots.frequency_Hz = static_cast<float>(frequency_Hz);
    fit.slots.psi_rad =
        beta == 0.0 ? kPiFloat / 2 : static_cast<float>(std::atan2(1.0 - beta, beta));
    return verified(fit, d, w.frequency_Hz, full_scale_A, limit_A, firmware);
}

std::string describeRefusal(const RollingFieldFit& fit, RollingFirmware firmware) {
    const char* name = firmware == RollingFirmware::MainNewArduino ? "main_new_arduino" : "main2";
    const char* what = "";
    switch (fit.refusal) {
        case RollingFieldRefusal::None:
            return std::string("the ") + name + " firmware renders this rotating field itself";
        case RollingFieldRefusal::NotFinite:
            what = "a term or the frequency is not a number";
            break;
        case RollingFieldRefusal::StaticField:
            what = "a rotating field at 0 Hz stands still, and the firmware's f = 0 has none";
            break;
        case RollingFieldRefusal::UnequalPair:
            what =
                "the two coils of a pair carry different duties (relative %.2g), and its "
                "field mode drives a pair with one duty";
            break;
        case RollingFieldRefusal::NotACircle:
            what =
                "in duty units the field is an ellipse, not a circle (relative %.2g: the "
                "calibration's per-axis gains or full scales differ), and the firmware has "
                "one amplitude for all three axes";
            break;
        case RollingFieldRefusal::BiasAcrossTheAxis:
            what =
                "its bias lies off the rotation axis (relative %.2g), and the firmware "
                "biases only along it (psi) or renormalises a uniform field";
            break;
        case RollingFieldRefusal::BiasTooLarge:
            what = "its cone bias is a duty of %.3g, beyond what cot(psi) can give";
            break;
        case RollingFieldRefusal::FixedAmplitude:
            what =
                "main2's rolling field has amplitude 1 (full scale) and no amplitude slot; "
                "this one needs %.3g";
            break;
        case RollingFieldRefusal::ConeAboutVertical:
            what =
                "a cone about the coils' z axis makes the firmware divide by tan(gamma) = 0 "
                "(gamma %.3g rad)";
            break;
        case RollingFieldRefusal::AboveLimit:
            what = "the firmware would render a peak %.6g times a coil's limit";
            break;
    }
    std::array<char, 256> detail{};
    std::snprintf(detail.data(), detail.size(), what, fit.detail);
    return std::string("the ") + name +
           " firmware cannot render this rotating field exactly: " + detail.data() +
           "; sampled on the host, one command a frame";
}

FieldValues valuesForRollingField(const RollingFieldSlots& s) {
    FieldValues v{};
    const auto set = [&](Field f, float value) { v[static_cast<std::size_t>(f)] = value; };
    set(Field::Amplitude, s.amplitude);
    set(Field::Bx, s.bx);
    set(Field::By, s.by);
    set(Field::Bz, s.bz);
    set(Field::Alpha, s.alpha_rad);
    set(Field::Gamma, s.gamma_rad);
    set(Field::Frequency, s.frequency_Hz);
    set(Field::Psi, s.psi_rad);
    return v;
}

}  // namespace microsteer::coils::serialtransfer
