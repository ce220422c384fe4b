#include "microsteer/core/RotatingField.h"

#include <algorithm>
#include <cmath>

namespace microsteer {

namespace {

// Moves `value` toward `goal` by at most `step`.
double approach(double value, double goal, double step) {
    return value + std::clamp(goal - value, -step, step);
}

// Moves an angle toward another along the shorter way round, by at most `step`.
double approachAngle_rad(double value, double goal, double step) {
    const double difference = wrapAngle_rad(goal - value);
    return wrapAngle_rad(value + std::clamp(difference, -step, step));
}

bool finite(const RotatingFieldWaveform& w) {
    return std::isfinite(w.amplitude_mT) && std::isfinite(w.frequency_Hz) &&
           std::isfinite(w.alpha_rad) && std::isfinite(w.gamma_rad) && std::isfinite(w.psi_rad);
}

}  // namespace

FieldVector_mT rotationAxis(const RotatingFieldWaveform& w) {
    const double s = std::sin(w.gamma_rad);
    return {s * std::cos(w.alpha_rad), s * std::sin(w.alpha_rad), std::cos(w.gamma_rad)};
}

FieldVector_mT rotatingField_mT(const RotatingFieldWaveform& w, double phase_rad) {
    const double ca = std::cos(w.alpha_rad);
    const double sa = std::sin(w.alpha_rad);
    const double cg = std::cos(w.gamma_rad);
    const double sg = std::sin(w.gamma_rad);
    const double cp = std::cos(phase_rad);
    const double sp = std::sin(phase_rad);
    // The firmware's rotating part (amplitude 1), then the cone: sin ψ of it plus cos ψ along n.
    const double rx = -ca * cg * cp + sa * sp;
    const double ry = -sa * cg * cp - ca * sp;
    const double rz = sg * cp;
    const FieldVector_mT n = rotationAxis(w);
    const double on_plane = std::sin(w.psi_rad);
    const double on_axis = std::cos(w.psi_rad);
    return {w.amplitude_mT * (on_plane * rx + on_axis * n.x),
            w.amplitude_mT * (on_plane * ry + on_axis * n.y),
            w.amplitude_mT * (on_plane * rz + on_axis * n.z)};
}

double rollingHeading_rad(double alpha_rad) {
    return wrapAngle_rad(alpha_rad - kPi / 2.0);
}

double alphaForRollingHeading_rad(double heading_rad) {
    return wrapAngle_rad(heading_rad + kPi / 2.0);
}

RotatingFieldGenerator::RotatingFieldGenerator(RotatingFieldRates rates) : rates_(rates) {}

void RotatingFieldGenerator::setTarget(const RotatingFieldWaveform& target) {
    if (finite(target))
        target_ = target;
}

void RotatingFieldGenerator::reset() {
    started_ = false;
    phase_rad_ = 0.0;
    rendered_.amplitude_mT = 0.0;
}

FieldVector_mT RotatingFieldGenerator::sample(double t_s) {
    if (!started_) {
        // Nothing was rendered before: the angles start where they are asked, the amplitude
        // at zero (so a start does not jump either).
        rendered_ = target_;
        rendered_.amplitude_mT = 0.0;
        phase_rad_ = 0.0;
        last_t_s_ = t_s;
        started_ = true;
        return rotatingField_mT(rendered_, phase_rad_);
    }
    const double dt_s = std::max(0.0, t_s - last_t_s_);
    last_t_s_ = std::max(last_t_s_, t_s);
    // The phase advances at the frequency of the interval just ended (the one rendered), so a
    // new frequency bends the waveform rather than jumping it.
    phase_rad_ = std::remainder(phase_rad_ + 2.0 * kPi * rendered_.frequency_Hz * dt_s, 2.0 * kPi);
    const double turn = rates_.max_turn_rate_rad_s * dt_s;
    rendered_.alpha_rad = approachAngle_rad(rendered_.alpha_rad, target_.alpha_rad, turn);
    rendered_.gamma_rad = approach(rendered_.gamma_rad, target_.gamma_rad, turn);
    rendered_.psi_rad = approach(rendered_.psi_rad, target_.psi_rad, turn);
    rendered_.amplitude_mT = approach(rendered_.amplitude_mT, target_.amplitude_mT,
                                      rates_.max_amplitude_rate_mT_s * dt_s);
    rendered_.frequency_Hz = target_.frequency_Hz;
    return rotatingField_mT(rendered_, phase_rad_);
}

}  // namespace microsteer
