#pragma once
// A bounded single-producer, single-consumer queue (Lamport's ring with acquire/release
// indices): tryPush() and drain() never block, never allocate and take no lock. At any time at
// most one thread pushes and at most one drains; a caller with several producer threads
// serialises them itself (CommandInbox).
//
// drain() hands each element to the consumer where it lies and leaves it there: the
// producer's next push into that slot replaces it, so an element's destructor (a path's
// vector, a script's shared_ptr) runs on the producer's thread, never on the consumer's.

#include <array>
#include <atomic>
#include <cstddef>
#include <utility>

namespace microsteer::pipeline {

template <class T, std::size_t Capacity>
class SpscRing {
    static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0,
                  "the capacity is a power of two (indices wrap by masking)");

  public:
    static constexpr std::size_t capacity() { return Capacity; }

    // Producer. False when the ring is full: `value` is then left as it was.
    bool tryPush(T&& value) {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        if (tail - head_seen_ == Capacity) {
            head_seen_ = head_.load(std::memory_order_acquire);
            if (tail - head_seen_ == Capacity)
                return false;
        }
        slots_[tail & kMask] = std::move(value);
        tail_.store(tail + 1, std::memory_order_release);
        return true;
    }

    // Consumer. Hands every element pushed so far to `consume(const T&)`, oldest first, and
    // frees each slot after its call returns; returns how many it handed over.
    template <class Consume>
    std::size_t drain(Consume&& consume) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        const std::size_t tail = tail_.load(std::memory_order_acquire);
        for (std::size_t i = head; i != tail; ++i) {
            consume(std::as_const(slots_[i & kMask]));
            head_.store(i + 1, std::memory_order_release);
        }
        return tail - head;
    }

  private:
    static constexpr std::size_t kMask = Capacity - 1;

    std::array<T, Capacity> slots_{};
    // Written by the consumer only: the next slot to hand over.
    alignas(64) std::atomic<std::size_t> head_{0};
    // Written by the producer only: the next slot to fill; and its last look at head_.
    alignas(64) std::atomic<std::size_t> tail_{0};
    std::size_t head_seen_{0};
};

}  // namespace microsteer::pipeline
