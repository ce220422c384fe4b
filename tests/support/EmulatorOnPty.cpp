#include "support/EmulatorOnPty.h"

#include <stdexcept>
#include <thread>
#include <utility>

namespace microsteer::testing {

namespace {

std::string joined(const std::vector<std::string>& words) {
    std::string text;
    for (const std::string& w : words)
        text += " " + w;
    return text;
}

}  // namespace

EmulatorOnPty::EmulatorOnPty(std::vector<std::string> flags, std::string executable,
                             std::chrono::milliseconds start_timeout)
    : process_(executable, flags, ChildProcess::Stderr::IntoLines) {
    // The first line is the tty path; usage errors and failures go to stderr, which is
    // collected too, so a failure is told with them.
    if (process_.waitForLine("/dev/", start_timeout)) {
        const std::vector<std::string> lines = process_.lines();
        if (!lines.empty() && lines.front().starts_with("/dev/")) {
            tty_path_ = lines.front();
            return;
        }
    }
    const std::optional<int> status = process_.wait(std::chrono::milliseconds(500));
    std::string why = executable + joined(flags) + ": did not start on a pseudo-terminal (";
    why += status ? "exited, wait status " + std::to_string(*status)
                  : "no tty path within " + std::to_string(start_timeout.count()) + " ms";
    why += "); it printed:\n" + allLines();
    throw std::runtime_error(why);
}

std::size_t EmulatorOnPty::count(std::string_view needle) const {
    std::size_t n = 0;
    for (const std::string& line : process_.lines())
        n += line.find(needle) != std::string::npos ? 1 : 0;
    return n;
}

std::optional<std::size_t> EmulatorOnPty::lineOf(std::string_view needle) const {
    const std::vector<std::string> lines = process_.lines();
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (lines[i].find(needle) != std::string::npos)
            return i;
    }
    return std::nullopt;
}

std::size_t EmulatorOnPty::countSettled(std::string_view needle) const {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return count(needle);
}

std::string EmulatorOnPty::allLines() const {
    std::string text;
    for (const std::string& line : process_.lines())
        text += line + "\n";
    return text;
}

}  // namespace microsteer::testing
