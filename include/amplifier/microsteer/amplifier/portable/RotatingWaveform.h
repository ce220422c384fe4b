#pragma once
// The rotating field of protocol v1's SET_WAVEFORM, rendered on the amplifier at its own update
// rate (docs/protocol.md, "SET_WAVEFORM"). The host has already turned the field into coil
// currents, so the amplifier needs no field model: each coil k carries
//     I_k(θ) = bias_k + cos_k · cos θ + sin_k · sin θ,      θ = 2π · (phase in turns)
// and the phase advances by f · dt at every update. The phase is an exact integer accumulator
// in millihertz·microseconds (10^9 of them a turn), so the rotation frequency is exact on the
// host and on the AVR alike, and a new waveform continues from the phase reached: changing f,
// the heading or the amplitude never restarts the rotation. Portable C++14 (V1FrameParser.h).

#include <stddef.h>
#include <stdint.h>

namespace microsteer {
namespace amplifier {
namespace portable {

// Coil channels, +x -x +y -y +z -z (the peer and the waveform).
constexpr size_t kCoils = 6;

// f [mHz] · dt [µs] = turns · 10^9.
constexpr int64_t kPhaseUnitsPerTurn = 1000000000;

struct WaveformTerms {
    int32_t bias_mA;
    int32_t cos_mA;
    int32_t sin_mA;
};

struct Waveform {
    int32_t frequency_mHz;  // signed: a negative frequency turns the other way
    WaveformTerms coil[kCoils];
};

// The exact peak of |bias + cos·cos θ + sin·sin θ| over θ is |bias| + sqrt(cos² + sin²); true
// when that is at most `limit_mA`, decided in integers (no square root, no rounding).
bool waveformPeakWithin(const WaveformTerms& terms, int32_t limit_mA);

class WaveformGenerator {
  public:
    // Plays `w`. While a waveform plays, the new one continues from the phase reached; from
    // stopped, it starts at phase 0 at the next update.
    void play(const Waveform& w);
    void stop() { playing_ = false; }
    bool playing() const { return playing_; }
    int32_t frequency_mHz() const { return waveform_.frequency_mHz; }

    // One update `dt_us` after the previous: the phase advances by f · dt (the frequency in
    // force now; the first update after a start renders phase 0), then each coil's current is
    // rendered. A negative dt counts as 0.
    void advance(int64_t dt_us);

    // The current each coil carries at the phase of the last update, in amperes.
    double current_A(size_t coil) const { return current_A_[coil]; }
    // The phase of the last update, in kPhaseUnitsPerTurn units: 0 .. 10^9 - 1.
    int64_t phaseUnits() const { return phase_; }

  private:
    void render();

    Waveform waveform_ = {};
    double bias_A_[kCoils] = {};
    double cos_A_[kCoils] = {};
    double sin_A_[kCoils] = {};
    bool playing_ = false;
    bool fresh_ = false;  // started since the last update: render phase 0
    int64_t phase_ = 0;
    double current_A_[kCoils] = {};
};

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
