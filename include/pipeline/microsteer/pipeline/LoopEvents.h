#pragma once
// What the loop tells the device event log (core/DeviceEventLog.h), under the labels of its
// devices ("coils: tty:/dev/pts/3", "source: sim", "loop"). LoopCore and the runners call it
// where a transition already happens (an arm, a disarm, a fault, a stall, the end of the
// source); it also watches the coils' status and the field commander's results for changes
// (fault flags appearing or clearing, the link lost, the current limit reached), so that a
// change is logged once, not once a frame.
//
// Every call is noexcept and allocates nothing (texts are formatted into a stack buffer and
// copied into the log's fixed slots): the loop thread logs at its real-time priority. Without
// a log (a LoopCore in a unit test) every call does nothing.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/FieldCommander.h"
#include "microsteer/core/DeviceEventLog.h"

namespace microsteer::pipeline {

class LoopEvents {
  public:
    LoopEvents() = default;
    LoopEvents(std::shared_ptr<DeviceEventLog> log, std::string coil_label,
               std::string source_label);

    void coils(std::string_view operation, EventSeverity severity, std::string_view text) noexcept;
    void source(std::string_view operation, EventSeverity severity, std::string_view text) noexcept;
    void loop(std::string_view operation, EventSeverity severity, std::string_view text) noexcept;

    // The coils' status of this frame: logs what changed since the last one (connected,
    // armed as the device says, fault flags). The first status seen is the baseline.
    void coilStatus(const coils::CoilStatus& status) noexcept;
    // A command's result: logs the start of a stretch of current-limited commands, and its
    // end once a whole second of source time has passed without one (so a limit touched on
    // every other frame is one event, not thirty a second).
    void commanded(const coils::CommandedCurrents& command, double source_time_s) noexcept;
    // The field went off: a limited stretch ends with it (silently).
    void fieldOff() noexcept { limited_ = false; }

    const std::shared_ptr<DeviceEventLog>& log() const { return log_; }

  private:
    std::shared_ptr<DeviceEventLog> log_;
    std::string coil_label_{"coils"};
    std::string source_label_{"source"};

    bool status_known_{false};
    bool connected_{false};
    bool device_armed_{false};
    std::uint32_t fault_flags_{0};

    bool limited_{false};
    double last_limited_s_{0.0};
    std::uint64_t limited_commands_{0};
    double lowest_scale_{1.0};
};

}  // namespace microsteer::pipeline
