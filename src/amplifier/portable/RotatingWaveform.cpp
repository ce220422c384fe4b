#include "microsteer/amplifier/portable/RotatingWaveform.h"

#include <math.h>

namespace microsteer {
namespace amplifier {
namespace portable {

namespace {

int64_t magnitude(int32_t v) {
    return v < 0 ? -static_cast<int64_t>(v) : static_cast<int64_t>(v);
}

// 2π / 10^9: phase units to radians.
constexpr double kRadiansPerUnit = 6.283185307179586 / 1e9;

// Longer than any gap between updates that matters (the watchdog stops a waveform after
// 200 ms); keeps f · dt far inside int64 for every int32 frequency.
constexpr int64_t kMaxStep_us = 1000000000;

}  // namespace

bool waveformPeakWithin(const WaveformTerms& terms, int32_t limit_mA) {
    // |bias| + r <= limit  <=>  limit - |bias| >= 0 and cos² + sin² <= (limit - |bias|)².
    // Every term is an int32, so each square is below 2^62 and their sum is taken unsigned.
    const int64_t room = static_cast<int64_t>(limit_mA) - magnitude(terms.bias_mA);
    if (room < 0)
        return false;
    const uint64_t c = static_cast<uint64_t>(magnitude(terms.cos_mA));
    const uint64_t s = static_cast<uint64_t>(magnitude(terms.sin_mA));
    const uint64_t r = static_cast<uint64_t>(room);
    return c * c + s * s <= r * r;
}

void WaveformGenerator::play(const Waveform& w) {
    if (!playing_) {
        phase_ = 0;
        fresh_ = true;
    }
    waveform_ = w;
    playing_ = true;
    // In amperes once here, not at every update (the AVR's floating point is software).
    for (size_t k = 0; k < kCoils; ++k) {
        bias_A_[k] = static_cast<double>(w.coil[k].bias_mA) / 1000.0;
        cos_A_[k] = static_cast<double>(w.coil[k].cos_mA) / 1000.0;
        sin_A_[k] = static_cast<double>(w.coil[k].sin_mA) / 1000.0;
    }
}

void WaveformGenerator::advance(int64_t dt_us) {
    if (!playing_)
        return;
    if (fresh_) {
        fresh_ = false;
    } else {
        if (dt_us < 0)
            dt_us = 0;
        if (dt_us > kMaxStep_us)
            dt_us = kMaxStep_us;
        phase_ =
            (phase_ + static_cast<int64_t>(waveform_.frequency_mHz) * dt_us) % kPhaseUnitsPerTurn;
        if (phase_ < 0)
            phase_ += kPhaseUnitsPerTurn;
    }
    render();
}

void WaveformGenerator::render() {
    const double theta = static_cast<double>(phase_) * kRadiansPerUnit;
    const double c = cos(theta);
    const double s = sin(theta);
    for (size_t k = 0; k < kCoils; ++k)
        current_A_[k] = bias_A_[k] + cos_A_[k] * c + sin_A_[k] * s;
}

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
