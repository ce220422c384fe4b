#pragma once
// SIGINT and SIGTERM as a pollable event, without a signal handler or global state: the
// signals are blocked in this thread (and so in every thread started after it) and picked up
// with sigtimedwait. A run loop asks pending() once per iteration and stops cleanly, so the
// coils are zeroed on Ctrl-C like on a normal exit.

#include <csignal>
#include <ctime>

namespace microsteer::cli {

class SignalWatch {
  public:
    SignalWatch() {
        sigemptyset(&set_);
        sigaddset(&set_, SIGINT);
        sigaddset(&set_, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &set_, &previous_);
    }
    ~SignalWatch() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
    SignalWatch(const SignalWatch&) = delete;
    SignalWatch& operator=(const SignalWatch&) = delete;

    // The signal that arrived (SIGINT or SIGTERM), or 0.
    int pending() {
        if (received_ != 0)
            return received_;
        const timespec zero{0, 0};
        const int s = sigtimedwait(&set_, nullptr, &zero);
        if (s > 0)
            received_ = s;
        return received_;
    }

  private:
    sigset_t set_{};
    sigset_t previous_{};
    int received_{0};
};

}  // namespace microsteer::cli
