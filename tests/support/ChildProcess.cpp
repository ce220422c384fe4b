#include "support/ChildProcess.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>

namespace microsteer::testing {

ChildProcess::ChildProcess(const std::string& executable, const std::vector<std::string>& args,
                           Stderr stderr_goes) {
    int fds[2];
    if (::pipe(fds) != 0)
        throw std::runtime_error("pipe failed");
    std::vector<std::string> argv_store{executable};
    argv_store.insert(argv_store.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : argv_store)
        argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0)
        throw std::runtime_error("fork failed");
    if (pid_ == 0) {
        ::dup2(fds[1], STDOUT_FILENO);
        if (stderr_goes == Stderr::IntoLines)
            ::dup2(fds[1], STDERR_FILENO);
        ::close(fds[0]);
        ::close(fds[1]);
        ::execv(executable.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(fds[1]);
    out_fd_ = fds[0];
    reader_ = std::thread([this] {
        std::string partial;
        char buf[4096];
        while (true) {
            const ssize_t n = ::read(out_fd_, buf, sizeof buf);
            if (n <= 0)
                break;
            partial.append(buf, static_cast<std::size_t>(n));
            std::size_t nl;
            while ((nl = partial.find('\n')) != std::string::npos) {
                {
                    const std::lock_guard lock(mutex_);
                    lines_.push_back(partial.substr(0, nl));
                }
                partial.erase(0, nl + 1);
                cv_.notify_all();
            }
        }
        const std::lock_guard lock(mutex_);
        eof_ = true;
        cv_.notify_all();
    });
}

ChildProcess::~ChildProcess() {
    if (!reaped_) {
        signal(SIGTERM);
        if (!wait(std::chrono::milliseconds(3000))) {
            signal(SIGKILL);
            wait(std::chrono::milliseconds(3000));
        }
    }
    if (reader_.joinable())
        reader_.join();
    if (out_fd_ >= 0)
        ::close(out_fd_);
}

void ChildProcess::signal(int sig) {
    if (!reaped_ && pid_ > 0)
        ::kill(pid_, sig);
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
    if (reaped_)
        return 0;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
        int status = 0;
        const pid_t r = ::waitpid(pid_, &status, WNOHANG);
        if (r == pid_) {
            reaped_ = true;
            return status;
        }
        if (std::chrono::steady_clock::now() >= deadline)
            return std::nullopt;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

std::optional<std::string> ChildProcess::waitForLine(std::string_view needle,
                                                     std::chrono::milliseconds timeout,
                                                     std::size_t from_line) {
    std::unique_lock lock(mutex_);
    std::optional<std::string> found;
    cv_.wait_for(lock, timeout, [&] {
        for (std::size_t i = from_line; i < lines_.size(); ++i) {
            if (lines_[i].find(needle) != std::string::npos) {
                found = lines_[i];
                return true;
            }
        }
        return eof_;
    });
    return found;
}

std::vector<std::string> ChildProcess::lines() const {
    const std::lock_guard lock(mutex_);
    return lines_;
}

std::size_t ChildProcess::lineCount() const {
    const std::lock_guard lock(mutex_);
    return lines_.size();
}

std::optional<double> logTime(const std::string& line) {
    const auto open = line.find('[');
    const auto close = line.find(']');
    if (open == std::string::npos || close == std::string::npos || close < open)
        return std::nullopt;
    return std::strtod(line.c_str() + open + 1, nullptr);
}

}  // namespace microsteer::testing
