#include "microsteer/pipeline/LoopEvents.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "microsteer/coils/CoilFaultText.h"

namespace microsteer::pipeline {

namespace {
// Fault flags as "0x11 (overcurrent, link lost)", into `out`, without allocating.
void describeFlags(std::uint32_t flags, std::array<char, 160>& out) {
    int n = std::snprintf(out.data(), out.size(), "0x%x", static_cast<unsigned>(flags));
    if (flags == 0)
        return;
    const char* separator = " (";
    for (std::uint32_t bit = 1; bit != 0 && n > 0 && n < int(out.size()); bit <<= 1) {
        if ((flags & bit) == 0)
            continue;
        n += std::snprintf(out.data() + n, out.size() - std::size_t(n), "%s%s", separator,
                           coils::toString(static_cast<coils::CoilFault>(bit)));
        separator = ", ";
    }
    if (n > 0 && n < int(out.size()))
        std::snprintf(out.data() + n, out.size() - std::size_t(n), ")");
}
}  // namespace

LoopEvents::LoopEvents(std::shared_ptr<DeviceEventLog> log, std::string coil_label,
                       std::string source_label)
    : log_(std::move(log))
    , coil_label_(std::move(coil_label))
    , source_label_(std::move(source_label)) {}

void LoopEvents::coils(std::string_view operation, EventSeverity severity,
                       std::string_view text) noexcept {
    if (log_)
        log_->append(coil_label_, operation, severity, text);
}

void LoopEvents::source(std::string_view operation, EventSeverity severity,
                        std::string_view text) noexcept {
    if (log_)
        log_->append(source_label_, operation, severity, text);
}

void LoopEvents::loop(std::string_view operation, EventSeverity severity,
                      std::string_view text) noexcept {
    if (log_)
        log_->append("loop", operation, severity, text);
}

void LoopEvents::coilStatus(const coils::CoilStatus& status) noexcept {
    if (!log_)
        return;
    if (!status_known_) {
        status_known_ = true;
        connected_ = status.connected;
        device_armed_ = status.armed;
        fault_flags_ = status.fault_flags;
        return;
    }
    // The device's message is copied into the event as is (string_view: no allocation).
    const std::string_view message = status.message;
    if (status.connected != connected_) {
        coils(status.connected ? "link up" : "link lost",
              status.connected ? EventSeverity::Info : EventSeverity::Fault, message);
        connected_ = status.connected;
    }
    if (status.fault_flags != fault_flags_) {
        std::array<char, 160> flags{};
        describeFlags(status.fault_flags, flags);
        std::array<char, 400> text{};
        if (status.fault_flags == 0) {
            std::snprintf(text.data(), text.size(), "fault flags cleared (were 0x%x)",
                          static_cast<unsigned>(fault_flags_));
            coils("fault cleared", EventSeverity::Info, text.data());
        } else {
            std::snprintf(text.data(), text.size(), "flags %s: %.*s", flags.data(),
                          static_cast<int>(message.size()), message.data());
            coils("fault", EventSeverity::Fault, text.data());
        }
        fault_flags_ = status.fault_flags;
    }
    if (status.armed != device_armed_) {
        coils(status.armed ? "armed (device)" : "disarmed (device)", EventSeverity::Info,
              status.armed ? std::string_view("the device reports armed") : message);
        device_armed_ = status.armed;
    }
}

void LoopEvents::commanded(const coils::CommandedCurrents& command, double source_time_s) noexcept {
    if (!log_)
        return;
    const bool limited_now = command.limit_scale < 1.0;
    if (limited_now) {
        if (!limited_) {
            limited_ = true;
            limited_commands_ = 0;
            lowest_scale_ = 1.0;
            std::array<char, 160> text{};
            std::snprintf(text.data(), text.size(),
                          "current limit reached: the requested field scaled to %.0f %% "
                          "(direction kept)",
                          command.limit_scale * 100.0);
            coils("limit hit", EventSeverity::Warning, text.data());
        }
        ++limited_commands_;
        lowest_scale_ = std::min(lowest_scale_, command.limit_scale);
        last_limited_s_ = source_time_s;
    } else if (limited_ && source_time_s - last_limited_s_ >= 1.0) {
        limited_ = false;
        std::array<char, 160> text{};
        std::snprintf(text.data(), text.size(),
                      "within the current limit again (%llu commands limited, down to %.0f %%)",
                      static_cast<unsigned long long>(limited_commands_), lowest_scale_ * 100.0);
        coils("limit clear", EventSeverity::Info, text.data());
    }
}

}  // namespace microsteer::pipeline
