#pragma once
// The loop's one call from "the field the controller wants" to "the currents to send".

#include <chrono>

#include "microsteer/coils/ActuationModel.h"
#include "microsteer/coils/CameraToCoilFrame.h"
#include "microsteer/coils/CurrentLimiter.h"
#include "microsteer/coils/CurrentLimits.h"
#include "microsteer/coils/SlewRateLimiter.h"
#include "microsteer/core/CoilWaveform.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/CurrentEncoding.h"
#include "microsteer/core/RotatingField.h"

namespace microsteer::coils {

struct CommandedCurrents {
    CoilCurrents_A currents_A{};     // within the limits and on the wire's grid: send these
    FieldVector_mT achieved_lab_mT;  // what these currents produce, in the lab frame
    double limit_scale{1.0};         // CurrentLimiter's factor on the request, in [0, 1]
    bool limited{false};             // the current or the slew limit changed the request
    bool slew_limited{false};        // the slew limit alone (the target comes in later steps)
};

// A rotating field for a device that renders it itself (CoilDriver::applyWaveform).
struct CommandedWaveform {
    CoilWaveform_A waveform{};  // every coil's peak within its limit, terms on the wire's grid
    // The waveform's currents and field at the phase the host's generator is at: telemetry's
    // idea of what the coils carry now (the device's own phase is its own).
    CommandedCurrents now{};
};

// lab field → coil frame → minimum-norm currents → direction-preserving current limit →
// slew limit → quantisation toward zero onto the wire's grid (`encoding`). Holds the slew
// state, so there is one FieldCommander per coil system, owned by the loop thread. Allocates
// nothing per call.
//
// The limits are first brought onto the wire's grid, toward zero (a 1.5 mA limit is 1 mA on an
// int32 mA wire), so the limiter works in the wire's own units and quantising a limited
// current toward zero can never exceed them. Quantisation turns the field by less than one
// quantum per coil (docs/coils.md, "Quantisation").
class FieldCommander {
  public:
    // Throws std::invalid_argument for invalid limits (configuration time), and for a limit
    // below the encoding's resolution (it would be zero on the wire).
    FieldCommander(ActuationModel model, const CurrentLimits& limits,
                   CameraToCoilFrame frame = CameraToCoilFrame{},
                   CurrentEncoding encoding = CurrentEncoding::Exact);

    // One call per loop iteration; dt is the measured time since the previous call. A desired
    // field with a NaN or infinite component is treated as a stop (zero at once).
    CommandedCurrents command(const FieldVector_mT& desired_lab_mT,
                              std::chrono::steady_clock::duration dt);

    // The rotating field `w` in coil terms: its static bias and the two vectors spanning its
    // rotation plane (rotatingField_mT at phases 0, π/2, π), each through the same frame and
    // model as a static field. Limited as a whole so that every coil's peak over a turn,
    // |bias| + sqrt(cos² + sin²), stays within its limit (one factor for all three parts: the
    // field keeps its shape and only shrinks), then each term toward zero onto the wire's grid
    // (which can only lower a peak). No slew limit: the device renders the turn itself and the
    // generator ramps amplitude and angles; the slew state is reset to zero, so a static
    // command after a waveform ramps up from zero. `phase_rad` only fills `now`.
    CommandedWaveform commandWaveform(const RotatingFieldWaveform& w, double phase_rad);

    // Zero at once, bypassing the slew limit (a stop must not wait for a ramp). The next
    // command() ramps up from zero.
    CoilCurrents_A zero();

    const CoilCurrents_A& lastCurrents_A() const { return slew_.current_A(); }
    const ActuationModel& model() const { return model_; }
    // The limits as applied: the configured ones on the wire's grid (toward zero).
    const CurrentLimits& limits() const { return limits_; }
    CurrentEncoding encoding() const { return encoding_; }
    const CameraToCoilFrame& frame() const { return frame_; }

  private:
    double waveformScale(const CoilWaveform_A& w) const;

    ActuationModel model_;
    CurrentEncoding encoding_;
    CurrentLimits limits_;
    CameraToCoilFrame frame_;
    CurrentLimiter limiter_;
    SlewRateLimiter slew_;
};

}  // namespace microsteer::coils
