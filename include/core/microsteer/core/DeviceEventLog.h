#pragma once
// The one device event log of a session: every connect, arm, disarm, fault, limit hit,
// emergency stop, frame-watchdog stop and source failure, from whichever thread saw it (the
// loop thread, the GUI's e-stop, the device worker), in one order. The window shows it
// (View > Event log), the CLI prints it (--verbose), every recording stores it (events.csv).
//
// Design: a fixed ring of `capacity` slots, each a DeviceEvent stored as 64-bit atomic words
// under a per-slot sequence stamp (a seqlock). Writers take a ticket (one fetch_add) and
// write their own slot: no lock, no allocation, nothing a reader does can delay them, so the
// loop thread logs at real-time priority without waiting for the GUI. Readers poll "every
// event after sequence N" into their own buffer, without copying the whole log and without
// blocking anyone; an event that a writer is still writing ends the read (it is there at the
// next poll, so sequence numbers stay contiguous), and a slot overwritten while it was read is
// detected by its stamp, never returned torn. A reader that falls more than `capacity` events
// behind is told how many it lost (`ReadResult::lost`) and carries on with the oldest kept.
//
// A writer waits only for the writer one whole lap ahead of it in the same slot (capacity
// events appended while one writer is preempted mid-copy): with 4096 slots and events that
// come at human rates, never in practice.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "microsteer/core/DeviceEvent.h"

namespace microsteer {

class DeviceEventLog {
  public:
    static constexpr std::size_t kDefaultCapacity = 4096;

    // `capacity` slots (at least 2; a power of two is not needed).
    explicit DeviceEventLog(std::size_t capacity = kDefaultCapacity);
    ~DeviceEventLog();
    DeviceEventLog(const DeviceEventLog&) = delete;
    DeviceEventLog& operator=(const DeviceEventLog&) = delete;

    // Thread-safe, lock-free, allocation-free. Stamps the wall and the steady clock now and
    // returns the event's sequence number. Texts longer than their field are truncated and
    // end with "…".
    std::uint64_t append(std::string_view device, std::string_view operation,
                         EventSeverity severity, std::string_view text) noexcept;
    // The same with times chosen by the caller (`event.sequence` is ignored and assigned).
    std::uint64_t append(DeviceEvent event) noexcept;

    struct ReadResult {
        std::size_t count{0};   // events copied into `out`, in sequence order
        std::uint64_t lost{0};  // events after `after_sequence` overwritten before this read
        // Pass this as the next `after_sequence`: the last event copied or skipped as lost.
        std::uint64_t next_after{0};
    };
    // Thread-safe, lock-free, allocation-free: the events with a sequence number above
    // `after_sequence`, oldest first, as many as fit in `out`.
    ReadResult readAfter(std::uint64_t after_sequence, std::span<DeviceEvent> out) const noexcept;
    // For readers that may allocate (the GUI, the CLI, the recorder's feeder): everything
    // after `after_sequence`, at most `max_events`. `lost` (optional) adds the lost count.
    std::vector<DeviceEvent> readAfter(std::uint64_t after_sequence, std::size_t max_events,
                                       std::uint64_t* lost = nullptr,
                                       std::uint64_t* next_after = nullptr) const;

    // Sequence numbers handed out so far (the newest event, committed or being written).
    std::uint64_t lastSequence() const noexcept;
    std::size_t capacity() const noexcept { return capacity_; }

  private:
    struct Slot;
    const std::size_t capacity_;
    std::unique_ptr<Slot[]> slots_;
    std::atomic<std::uint64_t> next_ticket_{0};
};

// A reader's place in a log: each poll() returns what was appended since the previous one.
// Not thread-safe itself (one reader, one cursor).
class DeviceEventCursor {
  public:
    explicit DeviceEventCursor(std::shared_ptr<const DeviceEventLog> log,
                               std::uint64_t after_sequence = 0)
        : log_(std::move(log)), after_(after_sequence) {}
    // New events since the last poll (at most `max_events` at a time).
    std::vector<DeviceEvent> poll(std::size_t max_events = 1024);
    // Events this reader never saw because it fell a whole ring behind.
    std::uint64_t lost() const { return lost_; }
    std::uint64_t afterSequence() const { return after_; }
    const std::shared_ptr<const DeviceEventLog>& log() const { return log_; }

  private:
    std::shared_ptr<const DeviceEventLog> log_;
    std::uint64_t after_{0};
    std::uint64_t lost_{0};
};

}  // namespace microsteer
