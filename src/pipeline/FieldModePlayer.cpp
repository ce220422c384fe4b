#include "microsteer/pipeline/FieldModePlayer.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "microsteer/core/Angles.h"

namespace microsteer::pipeline {

namespace {

RotatingFieldRates ratesFor(const FieldModeSettings& s) {
    return RotatingFieldRates{degToRad(s.rolling_turn_rate_deg_s), s.rolling_amplitude_rate_mT_s};
}

}  // namespace

FieldModePlayer::FieldModePlayer(const FieldModeSettings& settings)
    : settings_(settings), generator_(ratesFor(settings)) {
    // A loop that starts in rolling mode rolls with its settings (without this its target
    // stayed the generator's default, amplitude 0, until the first SetFieldMode).
    if (settings.mode == FieldMode::Rolling)
        generator_.setTarget(openLoopWaveform());
}

void FieldModePlayer::set(const FieldModeSettings& settings,
                          std::shared_ptr<const FieldScript> script) {
    const bool new_mode = settings.mode != settings_.mode;
    const bool new_rates =
        settings.rolling_turn_rate_deg_s != settings_.rolling_turn_rate_deg_s ||
        settings.rolling_amplitude_rate_mT_s != settings_.rolling_amplitude_rate_mT_s;
    settings_ = settings;
    if (settings.mode == FieldMode::Scripted) {
        if (script != script_)
            script_started_ = false;
        script_ = std::move(script);
    } else {
        script_.reset();
    }
    if (new_mode || new_rates) {
        // New rates take a new generator; it starts from zero like any new mode.
        generator_ = RotatingFieldGenerator(ratesFor(settings));
        generator_running_ = false;
        script_started_ = false;
    }
    if (settings.mode == FieldMode::Rolling)
        generator_.setTarget(openLoopWaveform());
}

RotatingFieldWaveform FieldModePlayer::openLoopWaveform() const {
    return RotatingFieldWaveform{settings_.rolling_amplitude_mT, settings_.rolling_frequency_Hz,
                                 degToRad(settings_.rolling_alpha_deg),
                                 degToRad(settings_.rolling_gamma_deg),
                                 degToRad(settings_.rolling_psi_deg)};
}

void FieldModePlayer::stopped() {
    generator_.reset();
    generator_running_ = false;
    script_started_ = false;
}

const RotatingFieldWaveform* FieldModePlayer::rendered() const {
    return generator_running_ ? &generator_.rendered() : nullptr;
}

FieldModePlayer::OpenLoopField FieldModePlayer::openLoop(double t_s) {
    switch (settings_.mode) {
        case FieldMode::Manual: {
            const double a = degToRad(settings_.manual_direction_deg);
            const double m = settings_.manual_magnitude_mT;
            return {{m * std::cos(a), m * std::sin(a), settings_.manual_z_mT},
                    FieldOffReason::None,
                    "manual"};
        }
        case FieldMode::Rolling:
            generator_running_ = true;
            return {generator_.sample(t_s), FieldOffReason::None, "rolling"};
        case FieldMode::Scripted:
            return playScript(t_s);
        case FieldMode::ClosedLoop:
        case FieldMode::ClosedLoopRolling:
            break;
    }
    return {{}, FieldOffReason::NoGoal, "idle"};
}

FieldModePlayer::OpenLoopField FieldModePlayer::playScript(double t_s) {
    if (!script_ || script_->actions.empty())
        return {{}, FieldOffReason::NoGoal, "no script"};
    if (!script_started_) {
        script_started_ = true;
        script_start_s_ = t_s;
        generator_.reset();
        generator_running_ = false;
    }
    const double tau = t_s - script_start_s_;
    const auto& actions = script_->actions;
    // The action in force: the last one whose time has come (none before the first).
    const auto next = std::upper_bound(actions.begin(), actions.end(), tau,
                                       [](double t, const FieldAction& a) { return t < a.t_s; });
    if (next == actions.begin())
        return {{}, FieldOffReason::None, "script waiting"};
    const FieldAction& now = *std::prev(next);
    if (now.kind != FieldActionKind::Rolling && generator_running_) {
        generator_.reset();  // the next rolling action ramps up again
        generator_running_ = false;
    }
    switch (now.kind) {
        case FieldActionKind::Uniform:
            return {now.field_mT, FieldOffReason::None, "script: uniform"};
        case FieldActionKind::Rolling:
            // Consecutive rolling actions change the waveform phase-continuously.
            generator_.setTarget(now.waveform);
            generator_running_ = true;
            return {generator_.sample(t_s), FieldOffReason::None, "script: rolling"};
        case FieldActionKind::Off:
            return {{}, FieldOffReason::None, "script: off"};
        case FieldActionKind::End:
            break;
    }
    return {{}, FieldOffReason::ScriptEnded, "script ended"};
}

FieldVector_mT FieldModePlayer::rollAlong(const FieldVector_mT& steering_mT, double t_s) {
    RotatingFieldWaveform w = openLoopWaveform();
    if (steering_mT.x != 0.0 || steering_mT.y != 0.0) {
        w.alpha_rad = alphaForRollingHeading_rad(std::atan2(steering_mT.y, steering_mT.x));
    } else {
        w.alpha_rad = generator_.target().alpha_rad;
    }
    if (!generator_running_) {
        // Starting: the rolling direction is there at once (only the amplitude ramps).
        generator_.reset();
    }
    generator_.setTarget(w);
    generator_running_ = true;
    return generator_.sample(t_s);
}

FieldVector_mT FieldModePlayer::rollingHeadingVector(double magnitude_mT) const {
    if (!generator_running_)
        return {};
    const double heading = rollingHeading_rad(generator_.rendered().alpha_rad);
    return {magnitude_mT * std::cos(heading), magnitude_mT * std::sin(heading), 0.0};
}

}  // namespace microsteer::pipeline
