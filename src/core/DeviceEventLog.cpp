#include "microsteer/core/DeviceEventLog.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <thread>

namespace microsteer {

namespace {
constexpr std::size_t kWords = (sizeof(DeviceEvent) + sizeof(std::uint64_t) - 1) / 8;
using Words = std::array<std::uint64_t, kWords>;

// A slot's stamp: 0 = never written; 2t + 1 = ticket t being written; 2t + 2 = ticket t there.
constexpr std::uint64_t writing(std::uint64_t ticket) {
    return 2 * ticket + 1;
}
constexpr std::uint64_t committed(std::uint64_t ticket) {
    return 2 * ticket + 2;
}
}  // namespace

struct DeviceEventLog::Slot {
    std::atomic<std::uint64_t> stamp{0};
    // Atomic words, so that a reader racing a writer reads a torn copy legally (and throws it
    // away on the stamp), instead of a data race.
    std::array<std::atomic<std::uint64_t>, kWords> words{};
};

DeviceEventLog::DeviceEventLog(std::size_t capacity)
    : capacity_(std::max<std::size_t>(capacity, 2)), slots_(std::make_unique<Slot[]>(capacity_)) {}

DeviceEventLog::~DeviceEventLog() = default;

std::uint64_t DeviceEventLog::append(std::string_view device, std::string_view operation,
                                     EventSeverity severity, std::string_view text) noexcept {
    DeviceEvent e;
    e.wall_time = WallClock::now();
    e.steady_time = SteadyClock::now();
    e.device.assign(device);
    e.operation.assign(operation);
    e.severity = severity;
    e.text.assign(text);
    return append(e);
}

std::uint64_t DeviceEventLog::append(DeviceEvent event) noexcept {
    const std::uint64_t ticket = next_ticket_.fetch_add(1, std::memory_order_relaxed);
    event.sequence = ticket + 1;
    Slot& slot = slots_[ticket % capacity_];
    // The previous lap's writer of this slot must be done before this one starts.
    const std::uint64_t previous = ticket >= capacity_ ? committed(ticket - capacity_) : 0;
    while (slot.stamp.load(std::memory_order_acquire) != previous)
        std::this_thread::yield();
    Words words{};
    std::memcpy(words.data(), &event, sizeof event);
    slot.stamp.store(writing(ticket), std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i)
        slot.words[i].store(words[i], std::memory_order_relaxed);
    slot.stamp.store(committed(ticket), std::memory_order_release);
    return event.sequence;
}

DeviceEventLog::ReadResult DeviceEventLog::readAfter(std::uint64_t after_sequence,
                                                     std::span<DeviceEvent> out) const noexcept {
    ReadResult r;
    r.next_after = after_sequence;
    while (r.count < out.size()) {
        const std::uint64_t ticket = r.next_after;  // sequence next_after + 1
        const std::uint64_t head = next_ticket_.load(std::memory_order_acquire);
        if (ticket >= head)
            break;
        if (head - ticket > capacity_) {
            // Overwritten already: skip to the oldest event the ring can still hold.
            r.lost += head - capacity_ - ticket;
            r.next_after = head - capacity_;
            continue;
        }
        const Slot& slot = slots_[ticket % capacity_];
        const std::uint64_t before = slot.stamp.load(std::memory_order_acquire);
        if (before < committed(ticket))
            break;  // still being written: there at the next read
        Words words{};
        if (before == committed(ticket)) {
            for (std::size_t i = 0; i < kWords; ++i)
                words[i] = slot.words[i].load(std::memory_order_relaxed);
            std::atomic_thread_fence(std::memory_order_acquire);
        }
        if (before != committed(ticket) || slot.stamp.load(std::memory_order_relaxed) != before) {
            // A later lap took the slot (before or while it was read): that event is lost.
            ++r.lost;
            ++r.next_after;
            continue;
        }
        std::memcpy(static_cast<void*>(&out[r.count]), words.data(), sizeof(DeviceEvent));
        ++r.count;
        ++r.next_after;
    }
    return r;
}

std::vector<DeviceEvent> DeviceEventLog::readAfter(std::uint64_t after_sequence,
                                                   std::size_t max_events, std::uint64_t* lost,
                                                   std::uint64_t* next_after) const {
    const std::uint64_t head = next_ticket_.load(std::memory_order_acquire);
    const std::uint64_t available = head > after_sequence ? head - after_sequence : 0;
    std::vector<DeviceEvent> events(std::min<std::uint64_t>({available, max_events, capacity_}));
    const ReadResult r = readAfter(after_sequence, events);
    events.resize(r.count);
    if (lost != nullptr)
        *lost += r.lost;
    if (next_after != nullptr)
        *next_after = r.next_after;
    return events;
}

std::uint64_t DeviceEventLog::lastSequence() const noexcept {
    return next_ticket_.load(std::memory_order_acquire);
}

std::vector<DeviceEvent> DeviceEventCursor::poll(std::size_t max_events) {
    if (!log_)
        return {};
    return log_->readAfter(after_, max_events, &lost_, &after_);
}

}  // namespace microsteer
