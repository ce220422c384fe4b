#include "TerminationSignals.h"

#include <pthread.h>

#include <csignal>
#include <utility>

namespace microsteer::ui {
namespace {

sigset_t terminationSet() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    return set;
}

}  // namespace

void blockTerminationSignals() {
    const sigset_t set = terminationSet();
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

TerminationSignalWatcher::TerminationSignalWatcher(std::function<void(int)> on_signal)
    : on_signal_(std::move(on_signal)) {
    thread_ = std::thread([this] {
        const sigset_t set = terminationSet();
        for (;;) {
            int signal = 0;
            if (sigwait(&set, &signal) != 0 || stopping_.load()) {
                return;
            }
            on_signal_(signal);
        }
    });
}

TerminationSignalWatcher::~TerminationSignalWatcher() {
    // Wake the sigwait with a signal aimed at that thread only; the flag says it is ours.
    stopping_.store(true);
    pthread_kill(thread_.native_handle(), SIGTERM);
    thread_.join();
}

}  // namespace microsteer::ui
