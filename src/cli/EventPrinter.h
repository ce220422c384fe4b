#pragma once
// --verbose: the device event log (core/DeviceEventLog.h) on stderr as it grows, one line an
// event, "microsteer-cli run: event <UTC time>  <s since the run began>  <severity> <device>
// <operation>: <text>". The caller polls it where it already waits (between lockstep steps,
// in the threaded watch loop); a poll with nothing new costs one atomic load.

#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include "microsteer/core/DeviceEventLog.h"

namespace microsteer::cli {

class EventPrinter {
  public:
    // Prints nothing when `enabled` is false (no --verbose): the run still logs, the
    // recording still stores the events.
    EventPrinter(std::shared_ptr<const DeviceEventLog> log, std::string prefix, bool enabled,
                 SteadyTime origin = SteadyClock::now());

    // Each new event, with the prefix, to `err` (or to `print`, for a progress line).
    void printNew(std::ostream& err);
    void printNew(const std::function<void(const std::string&)>& print);

  private:
    DeviceEventCursor cursor_;
    std::string prefix_;
    bool enabled_;
    SteadyTime origin_;
    std::uint64_t lost_reported_{0};
};

}  // namespace microsteer::cli
