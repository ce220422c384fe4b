#pragma once
// A rotating field in coil terms, for a device that renders it itself (protocol v1's
// SET_WAVEFORM, docs/protocol.md): coil k carries
//     I_k(θ) = bias_A[k] + cos_A[k] · cos θ + sin_A[k] · sin θ,   θ advancing at 2π f.
// The device keeps its phase when the terms change, so a new waveform never makes the field
// jump. The peak of |I_k| over a turn is |bias| + sqrt(cos² + sin²) (peak_A): what limits
// check.

#include <cmath>
#include <cstddef>

#include "microsteer/core/Coils.h"

namespace microsteer {

struct CoilWaveform_A {
    double frequency_Hz{0.0};  // signed: negative turns the other way
    CoilCurrents_A bias_A{};
    CoilCurrents_A cos_A{};
    CoilCurrents_A sin_A{};
    bool operator==(const CoilWaveform_A&) const = default;

    double peak_A(std::size_t coil) const;
    // The currents at phase θ (what the device renders there).
    CoilCurrents_A at(double phase_rad) const;
};

inline double CoilWaveform_A::peak_A(std::size_t coil) const {
    return std::abs(bias_A[coil]) + std::hypot(cos_A[coil], sin_A[coil]);
}

inline CoilCurrents_A CoilWaveform_A::at(double phase_rad) const {
    const double c = std::cos(phase_rad);
    const double s = std::sin(phase_rad);
    CoilCurrents_A out{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        out[k] = bias_A[k] + cos_A[k] * c + sin_A[k] * s;
    return out;
}

}  // namespace microsteer
