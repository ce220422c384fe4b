#pragma once
// A field rotating about an axis: rolling (axis in the plane), spinning (axis vertical) and
// conical (a bias along the axis), with the parameters the lab's firmware uses, and a
// generator that renders it phase-continuously.
//
// The lab's convention (MaxSokolich/MicroRoboScopeFinal, Arduino/main_new_arduino/
// main_new_arduino.ino, the rolling-field block of loop()): with ω = 2πf,
//     B_roll = A (−cos α cos γ cos ωt + sin α sin ωt,
//                 −sin α cos γ cos ωt − cos α sin ωt,
//                  sin γ cos ωt)
// which is a field turning counter-clockwise (right hand) about the unit axis
//     n = (sin γ cos α, sin γ sin α, cos γ):
// α is the heading of the axis in the plane (counter-clockwise from +x), γ its angle from the
// vertical +z (γ = 90°: axis in the plane, the bead rolls; γ = 0: axis vertical, it spins).
// The firmware adds cot ψ · n and divides by (1 + cot ψ): a static bias along the axis, so
// the field sweeps a cone of half-angle ψ about n (ψ = 90°: no bias, a plain rotation).
// We use the same α, γ, ψ and the same field direction (the firmware's at A = 1); the
// magnitude here is always amplitude_mT, where the firmware's (1 + cot ψ) normalisation
// makes it shrink with ψ.

#include "microsteer/core/Angles.h"
#include "microsteer/core/Coils.h"

namespace microsteer {

struct RotatingFieldWaveform {
    double amplitude_mT{0.0};
    double frequency_Hz{0.0};     // revolutions per second; 0 holds the field still
    double alpha_rad{0.0};        // heading of the rotation axis in the plane
    double gamma_rad{kPi / 2.0};  // the axis' angle from +z: π/2 rolls, 0 spins
    double psi_rad{kPi / 2.0};    // cone half-angle about the axis: π/2 = plain rotation
    bool operator==(const RotatingFieldWaveform&) const = default;
};

// The unit rotation axis n (right-hand sense of the rotation).
FieldVector_mT rotationAxis(const RotatingFieldWaveform& w);

// The field at rotation phase `phase_rad` (the firmware's ωt).
FieldVector_mT rotatingField_mT(const RotatingFieldWaveform& w, double phase_rad);

// A bead on the floor below it (the glass under the sample, z up) rolls like a wheel on its
// axis: along n × z, i.e. at heading α − 90°. These two convert between the two headings.
double rollingHeading_rad(double alpha_rad);
double alphaForRollingHeading_rad(double heading_rad);

struct RotatingFieldRates {
    // How fast α, γ and ψ may turn (each). 360°/s reverses a rolling direction in 0.5 s,
    // faster than a bead rolling at a few µm/s needs.
    double max_turn_rate_rad_s{2.0 * kPi};
    // How fast the amplitude may change; a start ramps up from zero.
    double max_amplitude_rate_mT_s{20.0};
};

// Renders a RotatingFieldWaveform at any sample times without a jump: the phase is the
// integral of 2πf (a new frequency continues from the phase reached), and α, γ, ψ and the
// amplitude move towards a new target at bounded rates. So between two samples dt apart the
// field moves by at most
//     A (2π f + 3 · max_turn_rate) dt + max_amplitude_rate · dt
// whatever the target does. Not thread-safe; one generator per field, owned by its user.
class RotatingFieldGenerator {
  public:
    explicit RotatingFieldGenerator(RotatingFieldRates rates = {});

    // Where the waveform should go; the frequency applies from the next sample on, the rest
    // is approached at the rates above. Non-finite values are ignored.
    void setTarget(const RotatingFieldWaveform& target);
    const RotatingFieldWaveform& target() const { return target_; }

    // The field at time t_s (times must not go back; the first sample is at phase 0).
    FieldVector_mT sample(double t_s);

    // What the last sample rendered (its amplitude, angles and frequency).
    const RotatingFieldWaveform& rendered() const { return rendered_; }
    double phase_rad() const { return phase_rad_; }

    // Start over: phase 0 and amplitude 0 at the next sample (a restart ramps up again).
    void reset();

  private:
    RotatingFieldRates rates_;
    RotatingFieldWaveform target_{};
    RotatingFieldWaveform rendered_{};
    double phase_rad_{0.0};
    double last_t_s_{0.0};
    bool started_{false};
};

}  // namespace microsteer
