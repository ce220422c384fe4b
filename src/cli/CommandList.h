#pragma once
// The names and one-line summaries of microsteer-cli's commands, and the error handling every
// command runs under, shared by the front end (FrontMain.cpp) and the full executable
// (main.cpp) so that both print the same usage and the same messages.

#include <array>
#include <functional>
#include <optional>
#include <ostream>
#include <string_view>

#include "Commands.h"

namespace microsteer::cli {

struct CommandInfo {
    std::string_view name;
    std::string_view summary;
};

// Add a line here for every command of Commands.h (and its function to main.cpp's table).
inline constexpr std::array<CommandInfo, 9> kCommandList{{
    {"detect", "find and link particles in a video or image sequence (CSV out)"},
    {"run", "run the closed loop headless on a source and coils; print statistics"},
    {"trials", "closed-loop trials in the simulated world, summarised in one table"},
    {"calibrate-coils", "fit the coil actuation matrix from Hall-probe measurements (CSV -> JSON)"},
    {"calibrate-frame",
     "find the camera-to-coil rotation and mirror from the robot's motion (writes settings)"},
    {"list-devices", "list serial ports and USB devices (VID:PID, strings) usable as coils"},
    {"analyze", "metrics of a recorded run from its telemetry CSV; --plot writes a PNG"},
    {"settings-table", "every setting's range and default, as the table in docs/settings.md"},
    {"realism", "background spectrum and bead profile: real bright-field vs simulated frames"},
}};

// The exit status when argv names no command to run: none given (usage on stderr, 2), --help
// (usage, 0), an unknown name (one line, 2). Nothing when argv[1] is a command.
std::optional<int> answerWithoutACommand(int argc, char** argv);

// Runs one command: a UsageError is one line and status 2, any other exception one line naming
// the command and status 1; NeedsFullCli passes through (the front end acts on it).
int runGuarded(std::string_view name, const std::function<int()>& command, std::ostream& err);

}  // namespace microsteer::cli
