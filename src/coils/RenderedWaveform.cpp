#include "RenderedWaveform.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "microsteer/core/Angles.h"

namespace microsteer::coils {

namespace {

double seconds(SteadyTime::duration d) {
    return std::chrono::duration<double>(d).count();
}

}  // namespace

double RenderedWaveform::phaseAt_rad(SteadyTime t) const {
    if (!waveform_)
        return 0.0;
    return phase_at_send_rad_ + 2.0 * kPi * waveform_->frequency_Hz * seconds(t - sent_at_);
}

void RenderedWaveform::sent(const CoilWaveform_A& waveform, SteadyTime at) {
    if (waveform_ && !acknowledged_)
        acknowledged(at);  // never answered yet: its switch lies somewhere before now
    started_from_none_ = !waveform_;
    phase_at_send_rad_ = waveform_ ? std::remainder(phaseAt_rad(at), 2.0 * kPi) : 0.0;
    previous_frequency_Hz_ = waveform_ ? waveform_->frequency_Hz : 0.0;
    if (started_from_none_)
        uncertainty_rad_ = 0.0;
    waveform_ = waveform;
    acknowledged_ = false;
    sent_at_ = at;
}

void RenderedWaveform::acknowledged(SteadyTime at) {
    if (!waveform_ || acknowledged_)
        return;
    acknowledged_ = true;
    // The amplifier switched somewhere in [sent, ACK]: before that it still turned at the old
    // frequency (from none: it stood at θ = 0), so the phase is known only to within this.
    const double window_s = std::max(0.0, seconds(at - sent_at_));
    const double df = started_from_none_ ? waveform_->frequency_Hz
                                         : waveform_->frequency_Hz - previous_frequency_Hz_;
    uncertainty_rad_ += 2.0 * kPi * std::abs(df) * window_s;
}

void RenderedWaveform::stop() {
    waveform_.reset();
    acknowledged_ = false;
    uncertainty_rad_ = 0.0;
}

RenderedWaveform::Expectation RenderedWaveform::atMeasuredPhase(const CoilWaveform_A& w,
                                                                const CoilCurrents_A& measured_A) {
    // Normal equations of min over (c, s) of sum_k (m_k - bias_k - cos_k c - sin_k s)^2.
    double cc = 0.0, cs = 0.0, ss = 0.0, cr = 0.0, sr = 0.0;
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        const double r = measured_A[k] - w.bias_A[k];
        cc += w.cos_A[k] * w.cos_A[k];
        cs += w.cos_A[k] * w.sin_A[k];
        ss += w.sin_A[k] * w.sin_A[k];
        cr += w.cos_A[k] * r;
        sr += w.sin_A[k] * r;
    }
    const double det = cc * ss - cs * cs;
    double phase_rad = 0.0;
    if (det > 1e-12 * (cc + ss) * (cc + ss))
        phase_rad = std::atan2((cc * sr - cs * cr) / det, (ss * cr - cs * sr) / det);
    return Expectation{w.at(phase_rad), {}};
}

std::optional<RenderedWaveform::Expectation> RenderedWaveform::expected(SteadyTime from,
                                                                        SteadyTime to) const {
    if (!waveform_ || !acknowledged_)
        return std::nullopt;
    const SteadyTime middle = from + (to - from) / 2;
    const double half_window_s = std::max(0.0, seconds(to - from)) / 2.0;
    const double spread_rad = std::min(
        kPi, uncertainty_rad_ + 2.0 * kPi * std::abs(waveform_->frequency_Hz) * half_window_s);
    Expectation e;
    e.current_A = waveform_->at(phaseAt_rad(middle));
    // |dI/dθ| <= sqrt(cos² + sin²): a phase error of Δθ moves a coil by at most that times Δθ.
    for (std::size_t k = 0; k < kCoilCount; ++k)
        e.spread_A[k] = std::hypot(waveform_->cos_A[k], waveform_->sin_A[k]) * spread_rad;
    return e;
}

}  // namespace microsteer::coils
