#include "microsteer/core/DeviceEvent.h"

#include <cstdio>
#include <ctime>

namespace microsteer {

std::string_view toString(EventSeverity severity) {
    switch (severity) {
        case EventSeverity::Info:
            return "info";
        case EventSeverity::Warning:
            return "warning";
        case EventSeverity::Fault:
            return "fault";
    }
    return "unknown";
}

std::string formatUtcMilliseconds(WallTime time) {
    const auto since_epoch_ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(time.time_since_epoch()).count();
    // Floor division, so that a time before 1970 still gets a millisecond in 0..999.
    std::time_t seconds = static_cast<std::time_t>(since_epoch_ms / 1000);
    long long ms = since_epoch_ms % 1000;
    if (ms < 0) {
        ms += 1000;
        --seconds;
    }
    std::tm tm{};
    gmtime_r(&seconds, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03lldZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
    return buf;
}

std::string formatEventLine(const DeviceEvent& event, SteadyTime steady_origin) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%10.6f s",
                  toSeconds(event.steady_time - steady_origin));
    std::string line = formatUtcMilliseconds(event.wall_time);
    line += "  ";
    line += seconds;
    line += "  ";
    const std::string_view severity = toString(event.severity);
    line += severity;
    line.append(severity.size() < 8 ? 8 - severity.size() : 1, ' ');
    line += event.device.view();
    line += "  ";
    line += event.operation.view();
    if (!event.text.empty()) {
        line += ": ";
        line += event.text.view();
    }
    return line;
}

}  // namespace microsteer
