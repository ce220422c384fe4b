#include "EventPrinter.h"

namespace microsteer::cli {

EventPrinter::EventPrinter(std::shared_ptr<const DeviceEventLog> log, std::string prefix,
                           bool enabled, SteadyTime origin)
    : cursor_(std::move(log)), prefix_(std::move(prefix)), enabled_(enabled), origin_(origin) {}

void EventPrinter::printNew(std::ostream& err) {
    printNew([&](const std::string& line) { err << line << "\n" << std::flush; });
}

void EventPrinter::printNew(const std::function<void(const std::string&)>& print) {
    if (!enabled_)
        return;
    const std::vector<DeviceEvent> events = cursor_.poll();
    if (cursor_.lost() != lost_reported_) {
        print(prefix_ + "event log: " + std::to_string(cursor_.lost() - lost_reported_) +
              " event(s) overwritten before they were printed");
        lost_reported_ = cursor_.lost();
    }
    for (const DeviceEvent& e : events)
        print(prefix_ + "event " + formatEventLine(e, origin_));
}

}  // namespace microsteer::cli
