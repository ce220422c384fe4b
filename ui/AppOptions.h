#pragma once
// The desktop app's command line. Parsed before Qt starts, so --help and bad flags work
// without a display.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace microsteer::ui {

struct AppOptions {
    std::optional<std::string> source;  // overrides the config's source.spec
    std::optional<std::string> coils;   // overrides the config's coils.spec
    std::optional<std::string> config;  // a settings JSON (the CLI's --config)
    std::optional<std::string> screenshot;
    std::optional<double> quit_after_s;
    bool gamepad{true};  // --no-gamepad: no SDL at all this session
    bool help{false};
};

// A bad flag or value: main prints what() on one line and exits with status 2.
struct AppUsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

AppOptions parseAppOptions(const std::vector<std::string>& args);
const char* appUsage();

}  // namespace microsteer::ui
