#pragma once
// The session's settings outlive the app: the window remembers them (as the settings JSON,
// in QSettings) when it closes, and the next start begins from them unless --config names a
// file. A researcher who tuned the controller, the detector or the devices finds them again.

#include <optional>
#include <string>

#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::ui {

void rememberSession(const pipeline::PipelineSettings& settings);

struct RecalledSession {
    std::optional<pipeline::PipelineSettings> settings;  // unset: nothing usable remembered
    std::string problem;  // why a remembered session was not usable (empty when none was)
};

RecalledSession recallSession();

}  // namespace microsteer::ui
