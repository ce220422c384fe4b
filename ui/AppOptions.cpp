#include "AppOptions.h"

#include <cmath>
#include <cstdlib>

namespace microsteer::ui {

const char* appUsage() {
    return "usage: microsteer [options]\n"
           "  --source SPEC      frames from: sim (default) | opencv:N | opencv:<pipeline> |\n"
           "                     file:PATH | images:PATTERN | genicam:ID\n"
           "  --coils SPEC       coils: sim (default) | tty:/dev/ttyACM0 | usb:VID:PID[:serial]\n"
           "  --config FILE      session settings JSON (Session > Export writes one)\n"
           "  --screenshot FILE  save a PNG of the main window after --quit-after seconds\n"
           "  --quit-after S     close the window after S seconds (default with --screenshot: 3)\n"
           "  --no-gamepad       do not use a gamepad (default: polled through SDL2; none\n"
           "                     attached is only a status line)\n"
           "  --help             this text\n";
}

AppOptions parseAppOptions(const std::vector<std::string>& args) {
    AppOptions o;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& flag = args[i];
        const auto value = [&]() -> std::string {
            if (i + 1 >= args.size()) {
                throw AppUsageError(flag + " needs a value (see --help)");
            }
            return args[++i];
        };
        if (flag == "--help" || flag == "-h") {
            o.help = true;
        } else if (flag == "--no-gamepad") {
            o.gamepad = false;
        } else if (flag == "--source") {
            o.source = value();
        } else if (flag == "--coils") {
            o.coils = value();
        } else if (flag == "--config") {
            o.config = value();
        } else if (flag == "--screenshot") {
            o.screenshot = value();
        } else if (flag == "--quit-after") {
            const std::string v = value();
            char* end = nullptr;
            const double s = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !std::isfinite(s) || s < 0.0) {
                throw AppUsageError("--quit-after: '" + v + "' is not a number of seconds >= 0");
            }
            o.quit_after_s = s;
        } else {
            throw AppUsageError("unknown option '" + flag + "' (see --help)");
        }
    }
    if (o.screenshot && !o.quit_after_s) {
        o.quit_after_s = 3.0;
    }
    return o;
}

}  // namespace microsteer::ui
