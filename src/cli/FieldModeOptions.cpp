#include "FieldModeOptions.h"

#include <string>
#include <vector>

#include "microsteer/pipeline/SettingsRanges.h"

namespace microsteer::cli {

namespace {

struct ModeOption {
    const char* name;
    std::vector<pipeline::FieldMode> modes;  // the modes it belongs to
};

// Which option goes with which mode: one given with another mode is a mistake worth naming.
const std::vector<ModeOption>& modeOptions() {
    using pipeline::FieldMode;
    static const std::vector<ModeOption> options{
        {"field-direction-deg", {FieldMode::Manual}},
        {"field-mt", {FieldMode::Manual}},
        {"field-z-mt", {FieldMode::Manual}},
        {"rolling-amplitude-mt", {FieldMode::Rolling, FieldMode::ClosedLoopRolling}},
        {"rolling-frequency-hz", {FieldMode::Rolling, FieldMode::ClosedLoopRolling}},
        {"rolling-alpha-deg", {FieldMode::Rolling}},
        {"rolling-gamma-deg", {FieldMode::Rolling, FieldMode::ClosedLoopRolling}},
        {"rolling-psi-deg", {FieldMode::Rolling, FieldMode::ClosedLoopRolling}},
        {"script", {FieldMode::Scripted}},
    };
    return options;
}

}  // namespace

void addFieldModeOptions(ArgParser& p) {
    p.option("mode", "MODE",
             "closed-loop (default) | manual | rolling | closed-loop-rolling | scripted")
        .option("field-direction-deg", "D",
                "manual: field direction in the plane (lab, CCW from +x)")
        .option("field-mt", "B", "manual: in-plane field magnitude")
        .option("field-z-mt", "BZ", "manual: vertical field")
        .option("rolling-amplitude-mt", "A", "rolling modes: rotating field amplitude")
        .option("rolling-frequency-hz", "F", "rolling modes: revolutions per second")
        .option("rolling-alpha-deg", "ALPHA",
                "rolling: heading of the rotation axis (the bead rolls at ALPHA - 90)")
        .option("rolling-gamma-deg", "GAMMA",
                "rolling modes: axis from vertical (90 rolls, 0 spins)")
        .option("rolling-psi-deg", "PSI", "rolling modes: cone half-angle (90 = plain rotation)")
        .option("script", "FILE.csv|FILE.json", "scripted: the timed field actions to play");
}

std::shared_ptr<const pipeline::FieldScript> fieldModeFromOptions(const ArgParser& p,
                                                                  pipeline::PipelineSettings& s) {
    pipeline::FieldModeSettings& f = s.field;
    if (p.given("mode")) {
        const std::optional<pipeline::FieldMode> mode = pipeline::parseFieldMode(p.get("mode"));
        if (!mode)
            throw UsageError("run: --mode must be one of " +
                             std::string(pipeline::fieldModeNames()) + ", got '" + p.get("mode") +
                             "'");
        f.mode = *mode;
    }
    for (const ModeOption& o : modeOptions()) {
        if (!p.given(o.name))
            continue;
        bool fits = false;
        for (pipeline::FieldMode m : o.modes)
            fits = fits || m == f.mode;
        if (!fits) {
            std::string modes;
            for (pipeline::FieldMode m : o.modes)
                modes += (modes.empty() ? "" : " or ") + std::string(pipeline::toString(m));
            throw UsageError(std::string("run: --") + o.name + " goes with --mode " + modes +
                             " (the mode is " + pipeline::toString(f.mode) + ")");
        }
    }
    const auto number = [&](const char* name, double& into) {
        if (p.given(name))
            into = p.getDouble(name);
    };
    number("field-direction-deg", f.manual_direction_deg);
    number("field-mt", f.manual_magnitude_mT);
    number("field-z-mt", f.manual_z_mT);
    number("rolling-amplitude-mt", f.rolling_amplitude_mT);
    number("rolling-frequency-hz", f.rolling_frequency_Hz);
    number("rolling-alpha-deg", f.rolling_alpha_deg);
    number("rolling-gamma-deg", f.rolling_gamma_deg);
    number("rolling-psi-deg", f.rolling_psi_deg);
    if (p.given("script"))
        f.script_file = p.get("script");
    if (Result<void> valid = pipeline::validateSettings(s); !valid)
        throw UsageError("run: " + valid.error().message);
    if (f.mode != pipeline::FieldMode::Scripted)
        return nullptr;
    if (f.script_file.empty())
        throw UsageError("run: --mode scripted needs --script FILE.csv or FILE.json");
    Result<pipeline::FieldScript> script = pipeline::readFieldScript(f.script_file);
    if (!script)
        throw UsageError("run: --script " + script.error().message);
    return std::make_shared<const pipeline::FieldScript>(std::move(script.value()));
}

}  // namespace microsteer::cli
