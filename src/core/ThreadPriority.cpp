#include "microsteer/core/ThreadPriority.h"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>

namespace microsteer {

ThreadPriorityReport requestRealtimePriorityForThisThread(int priority,
                                                          const std::string& thread_name) {
    ThreadPriorityReport report;
    const int lowest = sched_get_priority_min(SCHED_FIFO);
    const int highest = sched_get_priority_max(SCHED_FIFO);
    if (priority < lowest || priority > highest) {
        report.text = thread_name + ": normal priority (real-time priority " +
                      std::to_string(priority) + " is outside " + std::to_string(lowest) + ".." +
                      std::to_string(highest) + ")";
        return report;
    }
    sched_param parameters{};
    parameters.sched_priority = priority;
    const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters);
    if (error != 0) {
        report.text = thread_name +
                      ": normal priority (real-time scheduling refused: " + std::strerror(error) +
                      "; grant CAP_SYS_NICE or an rtprio limit for steadier coil timing)";
        return report;
    }
    report.realtime = true;
    report.priority = priority;
    report.text =
        thread_name + ": real-time priority (SCHED_FIFO " + std::to_string(priority) + ")";
    return report;
}

}  // namespace microsteer
