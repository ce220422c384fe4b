#pragma once
// The amplifier emulator (microsteer-amp-emulator) on a pseudo-terminal of its own, for the
// tests that drive it through a real tty: started with the given flags, its tty path known
// once it has printed it, killed and reaped on destruction (ChildProcess). A failure to start
// throws std::runtime_error naming the flags, the exit status and what the emulator printed,
// so the test fails with the reason instead of on an empty path.

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "support/ChildProcess.h"

namespace microsteer::testing {

class EmulatorOnPty {
  public:
    explicit EmulatorOnPty(std::vector<std::string> flags = {},
                           std::string executable = MICROSTEER_EMULATOR_EXE,
                           std::chrono::milliseconds start_timeout = std::chrono::seconds(10));

    // The slave side the host opens, e.g. /dev/pts/3.
    const std::string& ttyPath() const { return tty_path_; }
    // As a coil spec: tty:/dev/pts/3.
    std::string coilSpec() const { return "tty:" + tty_path_; }

    // Its stdout, one line per state change ("[   12.345678] armed").
    ChildProcess& process() { return process_; }
    const ChildProcess& process() const { return process_; }
    // Lines that contain `needle`, and the index of the first one.
    std::size_t count(std::string_view needle) const;
    std::optional<std::size_t> lineOf(std::string_view needle) const;
    // count() after a moment: the emulator logs from its own process, a line may be on its way.
    std::size_t countSettled(std::string_view needle) const;
    // Every line so far, each ending in a newline.
    std::string allLines() const;

  private:
    ChildProcess process_;
    std::string tty_path_;
};

}  // namespace microsteer::testing
