#pragma once
// The physical range of every setting (pipeline/SettingsTable.h) and the few rules that tie
// settings together, checked wherever settings enter: the settings file, the CLI's flags and
// openDevices. docs/settings.md holds the same table (settingsRangeTableMarkdown()).

#include <optional>
#include <string>
#include <string_view>

#include "microsteer/core/Result.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

// The simulator integrates 1 / (fps x internal_step_s) steps per frame; more than this and one
// frame takes seconds of CPU (a run that looks hung).
inline constexpr double kMaxSimulationStepsPerFrame = 1e5;
// Every step checks each pair of particles for contact (the robot, distractors and debris): at
// most this many pair checks per frame, about 0.4 s of one core (2001 particles at the default
// 30 fps and 0.5 ms step are 1.3e8).
inline constexpr double kMaxSimulationPairStepsPerFrame = 2e8;
// The detector's expected diameter in pixels (detector.diameter_px, or diameter_um over the
// source's um/px): below 2 px there is no shape to measure, above 200 px every candidate's
// window costs more than a frame period.
inline constexpr double kMinDetectorDiameter_px = 2.0;
inline constexpr double kMaxDetectorDiameter_px = 200.0;

// Ok, or InvalidArgument naming the first bad setting as section.key with its value and the
// range it must lie in; also the device specs (source.spec, coils.spec, coils.protocol).
Result<void> validateSettings(const PipelineSettings& settings);

// Ok when spec names a source this build can open: sim, replay:PATH, or a camera spec.
Result<void> checkSourceSpec(const std::string& spec);

struct SettingRange;
// "0.1 .. 10000 fps (or 0: the source's own)": how errors and the docs write a range.
std::string rangeText(const SettingRange& range);

// The range of one number setting, named "section.key" as in docs/settings.md; nullopt for
// a name that is not a number setting. Widgets take their limits from here, so a box can
// never offer a value that the settings check then refuses.
std::optional<SettingRange> findSettingRange(std::string_view section_dot_key);

// The Markdown table of every setting: key, type, range and unit, default.
std::string settingsRangeTableMarkdown();

}  // namespace microsteer::pipeline
