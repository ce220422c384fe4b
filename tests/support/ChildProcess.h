#pragma once
// A child process whose stdout (and, on request, stderr) is collected line by line (for the
// emulator's log, the host helper and the CLI), killed and reaped in the destructor.

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace microsteer::testing {

class ChildProcess {
  public:
    enum class Stderr { Inherited, IntoLines };
    ChildProcess(const std::string& executable, const std::vector<std::string>& args,
                 Stderr stderr_goes = Stderr::Inherited);
    ~ChildProcess();
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    // The first line that contains `needle` (searching all lines so far, then waiting).
    std::optional<std::string> waitForLine(std::string_view needle,
                                           std::chrono::milliseconds timeout,
                                           std::size_t from_line = 0);
    std::vector<std::string> lines() const;
    std::size_t lineCount() const;
    void signal(int sig);
    // Waits for exit; the exit status as from waitpid, or nullopt on timeout.
    std::optional<int> wait(std::chrono::milliseconds timeout);
    pid_t pid() const { return pid_; }

  private:
    pid_t pid_{-1};
    int out_fd_{-1};
    bool reaped_{false};
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::vector<std::string> lines_;
    bool eof_{false};
    std::thread reader_;
};

// Seconds from a "[   12.345678] text" log line.
std::optional<double> logTime(const std::string& line);

}  // namespace microsteer::testing
