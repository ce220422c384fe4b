#pragma once
// Wakes the amplifier driver's I/O thread out of its wait for bytes at once: an eventfd the
// thread polls beside the device (ByteTransport::read's `wake_fd`). notify() is one write(2)
// of a counter: lock-free, async-signal-safe and noexcept, so safeStop() may call it from any
// thread. If the kernel refuses an eventfd, fd() is -1 and the thread falls back to its 1 ms
// read slice. Private to the coils library.

namespace microsteer::coils {

class IoWakeup {
  public:
    IoWakeup();
    ~IoWakeup();
    IoWakeup(const IoWakeup&) = delete;
    IoWakeup& operator=(const IoWakeup&) = delete;

    int fd() const { return fd_; }
    void notify() noexcept;
    // Clears pending notifications (the waiter, before it looks at what changed).
    void drain() noexcept;

  private:
    int fd_{-1};
};

}  // namespace microsteer::coils
