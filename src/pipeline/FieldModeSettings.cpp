#include "microsteer/pipeline/FieldModeSettings.h"

#include <array>
#include <sstream>
#include <utility>

namespace microsteer::pipeline {

namespace {

constexpr std::array<std::pair<FieldMode, const char*>, 5> kNames{{
    {FieldMode::ClosedLoop, "closed-loop"},
    {FieldMode::Manual, "manual"},
    {FieldMode::Rolling, "rolling"},
    {FieldMode::ClosedLoopRolling, "closed-loop-rolling"},
    {FieldMode::Scripted, "scripted"},
}};

}  // namespace

const char* toString(FieldMode mode) {
    for (const auto& [m, name] : kNames) {
        if (m == mode)
            return name;
    }
    return "unknown";
}

std::optional<FieldMode> parseFieldMode(std::string_view text) {
    for (const auto& [m, name] : kNames) {
        if (text == name)
            return m;
    }
    return std::nullopt;
}

const char* fieldModeNames() {
    return "closed-loop, manual, rolling, closed-loop-rolling, scripted";
}

Result<void> checkFrequencyForFrameRate(const FieldModeSettings& s, double frames_per_s) {
    const bool rotates = s.mode == FieldMode::Rolling || s.mode == FieldMode::ClosedLoopRolling;
    if (!rotates || !(frames_per_s > 0.0))
        return {};
    if (2.0 * s.rolling_frequency_Hz >= frames_per_s) {
        std::ostringstream text;
        text << "a rolling frequency of " << s.rolling_frequency_Hz << " Hz needs more than "
             << 2.0 * s.rolling_frequency_Hz
             << " frames per second (the loop renders the field once per frame; the source "
                "gives "
             << frames_per_s << ")";
        return makeError(ErrorCategory::InvalidArgument, text.str());
    }
    return {};
}

}  // namespace microsteer::pipeline
