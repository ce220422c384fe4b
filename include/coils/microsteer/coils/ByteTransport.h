#pragma once
// A byte pipe to an amplifier: POSIX serial (ttyACM, ttyUSB, pseudo-terminals), libusb CDC-ACM,
// or in memory for tests. Owned by one thread (the driver's I/O thread); not thread-safe.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "microsteer/core/Result.h"

namespace microsteer::coils {

class ByteTransport {
  public:
    virtual ~ByteTransport() = default;
    ByteTransport(const ByteTransport&) = delete;
    ByteTransport& operator=(const ByteTransport&) = delete;

    // Writes every byte or fails: Timeout when the device does not take them in time,
    // Disconnected when it went away.
    virtual Result<void> write(std::span<const std::uint8_t> bytes,
                               std::chrono::milliseconds timeout) = 0;
    // Reads what is there (up to out.size()), waiting at most `timeout` for the first byte.
    // 0 bytes is a normal answer (nothing arrived); Disconnected when the device went away.
    virtual Result<std::size_t> read(std::span<std::uint8_t> out,
                                     std::chrono::milliseconds timeout) = 0;
    // The same, but also returns (0 bytes) as soon as `wake_fd` becomes readable: the driver's
    // eventfd, so a stop does not wait for the timeout. -1, or a transport that cannot poll a
    // file descriptor beside its device (libusb, in memory): plain read().
    virtual Result<std::size_t> readOrWake(std::span<std::uint8_t> out,
                                           std::chrono::milliseconds timeout, int wake_fd) {
        (void)wake_fd;
        return read(out, timeout);
    }
    virtual std::string describe() const = 0;

  protected:
    ByteTransport() = default;
};

}  // namespace microsteer::coils
