#pragma once
// The loop's field in every mode but plain closed loop: the manual field, the open-loop
// rotating field, the closed-loop rolling field (the controller's direction becomes the
// rolling heading) and a script. Owned and called by LoopCore on the loop thread, once per
// frame, with the frame's source time; allocates nothing per call.

#include <memory>
#include <string_view>

#include "microsteer/core/Coils.h"
#include "microsteer/core/RotatingField.h"
#include "microsteer/core/Telemetry.h"
#include "microsteer/pipeline/FieldModeSettings.h"
#include "microsteer/pipeline/FieldScript.h"

namespace microsteer::pipeline {

class FieldModePlayer {
  public:
    explicit FieldModePlayer(const FieldModeSettings& settings);

    // A new mode or new parameters. The rotating field continues phase-continuously when only
    // its parameters change; a new mode or a new script starts over. `script` is kept only in
    // scripted mode.
    void set(const FieldModeSettings& settings, std::shared_ptr<const FieldScript> script);
    const FieldModeSettings& settings() const { return settings_; }
    FieldMode mode() const { return settings_.mode; }

    struct OpenLoopField {
        FieldVector_mT field_mT{};
        FieldOffReason off{FieldOffReason::None};  // NoGoal (no script), ScriptEnded
        std::string_view phase{};                  // a static string for telemetry
    };
    // Manual, rolling and scripted: the field at t_s (the frame's source time).
    OpenLoopField openLoop(double t_s);

    // Closed-loop rolling: roll along the direction of `steering_mT` (the controller's field,
    // whose direction already carries its offset correction), with the rolling amplitude and
    // frequency. alpha = heading + 90° (the firmware's convention, RotatingField.h).
    FieldVector_mT rollAlong(const FieldVector_mT& steering_mT, double t_s);
    // The heading the field really rolls along now (alpha turns at a bounded rate), as a
    // vector of `magnitude_mT` in the plane: the controller learns the offset from it.
    FieldVector_mT rollingHeadingVector(double magnitude_mT) const;

    // The field went off (disarm, stop, fault, an unseen robot): a later start ramps the
    // rotating field up from zero and a script starts again from its first action.
    void stopped();

    // The rotating field being rendered, or nullptr when none is (for telemetry).
    const RotatingFieldWaveform* rendered() const;
    // The rotating field's phase at the last sample (the firmware's ωt).
    double renderedPhase_rad() const { return generator_.phase_rad(); }

  private:
    RotatingFieldWaveform openLoopWaveform() const;
    OpenLoopField playScript(double t_s);

    FieldModeSettings settings_;
    std::shared_ptr<const FieldScript> script_;
    RotatingFieldGenerator generator_;
    bool generator_running_{false};
    bool script_started_{false};
    double script_start_s_{0.0};
};

}  // namespace microsteer::pipeline
