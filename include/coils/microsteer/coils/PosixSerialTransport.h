#pragma once
// termios serial port in raw mode: /dev/ttyACM*, /dev/ttyUSB*, and pseudo-terminals in tests.
// Opened exclusively (TIOCEXCL) so a second program cannot interleave bytes with ours. Any baud
// the driver accepts, including 500000 (Linux termios2/BOTHER for non-standard rates).

#include <cstdint>
#include <memory>
#include <string>

#include "microsteer/coils/ByteTransport.h"

namespace microsteer::coils {

class PosixSerialTransport final : public ByteTransport {
  public:
    static Result<std::unique_ptr<PosixSerialTransport>> open(const std::string& path,
                                                              std::uint32_t baud);
    // Takes ownership of an open descriptor (open() is the way in; this is its building block).
    PosixSerialTransport(int fd, std::string path, std::uint32_t baud);
    ~PosixSerialTransport() override;

    Result<void> write(std::span<const std::uint8_t> bytes,
                       std::chrono::milliseconds timeout) override;
    Result<std::size_t> read(std::span<std::uint8_t> out,
                             std::chrono::milliseconds timeout) override;
    Result<std::size_t> readOrWake(std::span<std::uint8_t> out, std::chrono::milliseconds timeout,
                                   int wake_fd) override;
    std::string describe() const override;

  private:
    Error lost(const char* what, int error_number) const;

    int fd_{-1};
    std::string path_;
    std::uint32_t baud_{0};
};

}  // namespace microsteer::coils
