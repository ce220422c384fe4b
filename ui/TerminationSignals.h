#pragma once
// SIGINT / SIGTERM (Ctrl+C in the terminal, `kill`) end the app through its normal shutdown
// (coils to zero, threads joined) instead of killing it mid-frame. The signals are blocked
// in every thread and received by one small thread with sigwait, which may then call
// anything (here: ask the Qt event loop to quit), unlike a signal handler.

#include <atomic>
#include <functional>
#include <thread>

namespace microsteer::ui {

// Call first in main, before any thread starts: threads inherit the blocked mask.
void blockTerminationSignals();

class TerminationSignalWatcher {
  public:
    // `on_signal` runs on the watcher thread with the signal number.
    explicit TerminationSignalWatcher(std::function<void(int)> on_signal);
    ~TerminationSignalWatcher();
    TerminationSignalWatcher(const TerminationSignalWatcher&) = delete;
    TerminationSignalWatcher& operator=(const TerminationSignalWatcher&) = delete;

  private:
    std::atomic<bool> stopping_{false};
    std::function<void(int)> on_signal_;
    std::thread thread_;
};

}  // namespace microsteer::ui
