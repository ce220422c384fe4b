#pragma once
// What an amplifier renders while it plays a SET_WAVEFORM, as the host can know it: the host
// never sees the amplifier's phase, only when each waveform went out and when its ACK came
// back. The amplifier starts a waveform at θ = 0 and keeps its phase across new ones (every
// update adds 2π f dt with the f in force), so the host follows the same integral from the
// send times and widens its expectation by what it cannot know: the amplifier took each
// waveform somewhere between its send and its ACK, and measured a STATUS somewhere between
// its request and its reply. The open/shorted-coil check compares the measured currents
// against this, not against a static value. Private to the coils library; I/O thread only.

#include <optional>

#include "microsteer/core/Clock.h"
#include "microsteer/core/CoilWaveform.h"

namespace microsteer::coils {

class RenderedWaveform {
  public:
    struct Expectation {
        CoilCurrents_A current_A{};  // at the middle of the measuring window
        CoilCurrents_A spread_A{};   // how far the real value may be from it by phase alone
    };

    // A SET_WAVEFORM went out at `at` (replacing any waveform; the phase continues).
    void sent(const CoilWaveform_A& waveform, SteadyTime at);
    // Its ACK came back at `at`: from now on the amplifier plays it.
    void acknowledged(SteadyTime at);
    void stop();  // SET_CURRENTS, DISARM, a fault: nothing plays
    bool playing() const { return waveform_.has_value(); }
    const std::optional<CoilWaveform_A>& waveform() const { return waveform_; }

    // The lab firmware (SerialTransfer) renders from its own clock, micros() since its reset,
    // which the host never sees: the phase is the one that explains `measured_A` best (least
    // squares over the six coils, then onto the unit circle), and the expectation is the
    // waveform there. A coil that disagrees (open, shorted) cannot be explained by any phase
    // and shows in its residual; the other coils fix the phase.
    static Expectation atMeasuredPhase(const CoilWaveform_A& waveform,
                                       const CoilCurrents_A& measured_A);
    // For a measurement taken somewhere in [from, to]; nothing while an ACK is awaited.
    std::optional<Expectation> expected(SteadyTime from, SteadyTime to) const;

  private:
    double phaseAt_rad(SteadyTime t) const;

    std::optional<CoilWaveform_A> waveform_;
    bool acknowledged_{false};
    double previous_frequency_Hz_{0.0};  // what played before the one awaiting its ACK
    bool started_from_none_{false};
    SteadyTime sent_at_{};
    double phase_at_send_rad_{0.0};
    double uncertainty_rad_{0.0};
};

}  // namespace microsteer::coils
