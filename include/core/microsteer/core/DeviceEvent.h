#pragma once
// One entry of the device event log (DeviceEventLog.h): a device was connected, armed,
// disarmed, faulted, hit a limit, was stopped. A fixed-size value with no heap memory, so the
// loop thread can log one without allocating, and a log of them is a flat ring.

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "microsteer/core/Clock.h"

namespace microsteer {

using WallClock = std::chrono::system_clock;
using WallTime = WallClock::time_point;

// Text of at most N - 1 bytes, held inline. Longer text is cut at a UTF-8 character boundary
// and ends with "…", and `truncated()` says so: a log entry never allocates, and a reader
// always knows when it sees only the beginning.
template <std::size_t N>
class FixedText {
  public:
    static constexpr std::size_t kCapacity = N - 1;

    FixedText() = default;
    explicit FixedText(std::string_view text) noexcept { assign(text); }

    void assign(std::string_view text) noexcept;
    std::string_view view() const noexcept { return {bytes_.data(), size_}; }
    std::string str() const { return std::string(view()); }
    bool truncated() const noexcept { return truncated_; }
    bool empty() const noexcept { return size_ == 0; }

  private:
    std::array<char, N> bytes_{};
    std::uint16_t size_{0};
    bool truncated_{false};
};

enum class EventSeverity : std::uint8_t {
    Info = 1,  // a state change as asked: connected, armed, disarmed on request
    Warning,   // something went wrong and the loop coped: a limit hit, a skipped image
    Fault,     // the field went off because of it, or a device refused to work
};
std::string_view toString(EventSeverity severity);  // "info" | "warning" | "fault"

struct DeviceEvent {
    // 1 for the first event of a log, then contiguous.
    std::uint64_t sequence{0};
    WallTime wall_time{};      // UTC, for people and for matching other logs
    SteadyTime steady_time{};  // the loop's clock (frame times, fault times use it)
    FixedText<80> device;      // the device's label, e.g. "coils: tty:/dev/pts/3", "source: sim"
    FixedText<32> operation;   // what happened to it: "connect", "arm", "fault", "e-stop"
    EventSeverity severity{EventSeverity::Info};
    FixedText<240> text;  // for people: the outcome, the device's own message, the flags
};
static_assert(std::is_trivially_copyable_v<DeviceEvent>,
              "the log copies events word by word between threads");

// "2026-12-24T00:03:56.123Z": the wall clock in UTC with milliseconds.
std::string formatUtcMilliseconds(WallTime time);
// One line for people (the CLI's --verbose):
// "2026-12-24T00:03:56.123Z  12.345678 s  fault    coils: tty:/dev/pts/3  fault: flags 0x1 …"
// `steady_origin` is where the printed steady seconds count from (the run's start).
std::string formatEventLine(const DeviceEvent& event, SteadyTime steady_origin);

template <std::size_t N>
void FixedText<N>::assign(std::string_view text) noexcept {
    truncated_ = text.size() > kCapacity;
    std::size_t n = text.size();
    if (truncated_) {
        constexpr std::string_view kMark = "\xE2\x80\xA6";  // "…"
        n = kCapacity - kMark.size();
        // Do not cut a UTF-8 sequence: back up over its continuation bytes.
        while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0U) == 0x80U)
            --n;
        text.copy(bytes_.data(), n);
        kMark.copy(bytes_.data() + n, kMark.size());
        n += kMark.size();
    } else {
        text.copy(bytes_.data(), n);
    }
    bytes_[n] = '\0';
    size_ = static_cast<std::uint16_t>(n);
}

}  // namespace microsteer
