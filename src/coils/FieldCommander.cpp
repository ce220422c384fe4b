#include "microsteer/coils/FieldCommander.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "microsteer/core/Angles.h"

namespace microsteer::coils {

namespace {

// The limits on the wire's grid, toward zero: a quantised current within them is within the
// configured limits too, and quantising a limited current cannot step above them.
CurrentLimits onTheWiresGrid(const CurrentLimits& limits, CurrentEncoding encoding) {
    if (auto ok = limits.validate(); !ok)
        throw std::invalid_argument(ok.error().message);
    CurrentLimits quantised = limits;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        quantised.max_abs_A[k] = quantiseTowardZero_A(encoding, limits.max_abs_A[k]);
        if (!(quantised.max_abs_A[k] > 0.0)) {
            throw std::invalid_argument("current limit of coil " + std::to_string(k) + " (" +
                                        std::to_string(limits.max_abs_A[k]) +
                                        " A) is below the resolution of the wire (" +
                                        toString(encoding) + "): it would be 0 on the wire");
        }
    }
    return quantised;
}

}  // namespace

FieldCommander::FieldCommander(ActuationModel model, const CurrentLimits& limits,
                               CameraToCoilFrame frame, CurrentEncoding encoding)
    : model_(std::move(model))
    , encoding_(encoding)
    , limits_(onTheWiresGrid(limits, encoding))
    , frame_(frame)
    , limiter_(limits_.max_abs_A)
    , slew_(limits_.max_slew_A_per_s) {}

CommandedCurrents FieldCommander::command(const FieldVector_mT& desired_lab_mT,
                                          std::chrono::steady_clock::duration dt) {
    CommandedCurrents out;
    if (!std::isfinite(desired_lab_mT.x) || !std::isfinite(desired_lab_mT.y) ||
        !std::isfinite(desired_lab_mT.z)) {
        out.currents_A = zero();
        out.limit_scale = 0.0;
        out.limited = true;
        return out;
    }
    const LimitedCurrents limited =
        limiter_.limit(model_.currentsFor(frame_.toCoil(desired_lab_mT)));
    const SlewedCurrents slewed = slew_.step(limited.currents_A, dt);
    // The ramp stays between two currents that are within the limits, so this second pass only
    // ever removes a rounding ulp; it makes "never above the limit" depend on one component.
    out.currents_A = limiter_.limit(slewed.currents_A).currents_A;
    // Toward zero onto the wire's grid: |quantised| <= |limited| <= limit (on the grid), so no
    // coil can step above its limit; each coil moves by less than one quantum. The achieved
    // field below is that of the quantised currents, the ones the amplifier will really get.
    for (double& current_A : out.currents_A)
        current_A = quantiseTowardZero_A(encoding_, current_A);
    out.achieved_lab_mT = frame_.toLab(model_.fieldFor(out.currents_A));
    out.limit_scale = limited.scale;
    out.slew_limited = slewed.limited;
    out.limited = limited.limited || slewed.limited;
    return out;
}

CommandedWaveform FieldCommander::commandWaveform(const RotatingFieldWaveform& w,
                                                  double phase_rad) {
    CommandedWaveform out;
    const FieldVector_mT at0 = rotatingField_mT(w, 0.0);
    const FieldVector_mT at_pi = rotatingField_mT(w, kPi);
    const FieldVector_mT bias{(at0.x + at_pi.x) / 2, (at0.y + at_pi.y) / 2, (at0.z + at_pi.z) / 2};
    const FieldVector_mT cos_part{at0.x - bias.x, at0.y - bias.y, at0.z - bias.z};
    const FieldVector_mT at_half = rotatingField_mT(w, kPi / 2.0);
    const FieldVector_mT sin_part{at_half.x - bias.x, at_half.y - bias.y, at_half.z - bias.z};
    CoilWaveform_A& c = out.waveform;
    c.frequency_Hz = std::isfinite(w.frequency_Hz) ? w.frequency_Hz : 0.0;
    c.bias_A = model_.currentsFor(frame_.toCoil(bias));
    c.cos_A = model_.currentsFor(frame_.toCoil(cos_part));
    c.sin_A = model_.currentsFor(frame_.toCoil(sin_part));
    const double scale = waveformScale(c);
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        c.bias_A[k] = quantiseTowardZero_A(encoding_, c.bias_A[k] * scale);
        c.cos_A[k] = quantiseTowardZero_A(encoding_, c.cos_A[k] * scale);
        c.sin_A[k] = quantiseTowardZero_A(encoding_, c.sin_A[k] * scale);
    }
    slew_.stop();
    out.now.currents_A = c.at(phase_rad);
    out.now.achieved_lab_mT = frame_.toLab(model_.fieldFor(out.now.currents_A));
    out.now.limit_scale = scale;
    out.now.limited = scale < 1.0;
    return out;
}

// The largest factor in [0, 1] that keeps every coil's peak within its limit (limit / peak,
// never peak / limit: it must shrink the request). A term that is not a number: 0.
double FieldCommander::waveformScale(const CoilWaveform_A& w) const {
    double scale = 1.0;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const double peak = w.peak_A(k);
        if (!std::isfinite(peak))
            return 0.0;
        if (peak > limits_.max_abs_A[k])
            scale = std::min(scale, limits_.max_abs_A[k] / peak);
    }
    // limit / peak · terms can round an ulp above the limit: step down until it is within.
    for (int attempt = 0; attempt < 8 && scale < 1.0; ++attempt) {
        bool within = true;
        for (std::size_t k = 0; k < kCoilCount; ++k) {
            within = within && std::abs(w.bias_A[k] * scale) +
                                       std::hypot(w.cos_A[k] * scale, w.sin_A[k] * scale) <=
                                   limits_.max_abs_A[k];
        }
        if (within)
            return scale;
        scale = std::nextafter(scale, 0.0);
    }
    return scale < 1.0 ? 0.0 : scale;
}

CoilCurrents_A FieldCommander::zero() {
    return slew_.stop();
}

}  // namespace microsteer::coils
