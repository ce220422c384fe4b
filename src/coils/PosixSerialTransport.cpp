#include "microsteer/coils/PosixSerialTransport.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "LinuxCustomBaud.h"
#include "microsteer/core/Clock.h"

namespace microsteer::coils {

namespace {

speed_t standardSpeed(std::uint32_t baud) {
    switch (baud) {
        case 9600:
            return B9600;
        case 19200:
            return B19200;
        case 38400:
            return B38400;
        case 57600:
            return B57600;
        case 115200:
            return B115200;
        case 230400:
            return B230400;
        case 460800:
            return B460800;
        case 500000:
            return B500000;
        case 921600:
            return B921600;
        case 1000000:
            return B1000000;
        case 2000000:
            return B2000000;
        default:
            return 0;
    }
}

int remainingMs(SteadyTime deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
    return left.count() > 0 ? static_cast<int>(left.count()) : 0;
}

}  // namespace

Result<std::unique_ptr<PosixSerialTransport>> PosixSerialTransport::open(const std::string& path,
                                                                         std::uint32_t baud) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        const int e = errno;
        const ErrorCategory cat = (e == ENOENT || e == ENXIO || e == ENODEV)
                                      ? ErrorCategory::Disconnected
                                      : ErrorCategory::Fatal;
        return makeError(cat, "cannot open serial port " + path + ": " + std::strerror(e) +
                                  (e == EACCES ? " (add yourself to the dialout group)" : "") +
                                  (e == EBUSY ? " (another program has it open)" : ""));
    }
    auto t = std::make_unique<PosixSerialTransport>(fd, path, baud);
    if (::ioctl(fd, TIOCEXCL) != 0) {
        return makeError(ErrorCategory::Fatal,
                         "cannot open " + path + " exclusively: " + std::strerror(errno));
    }
    termios tio{};
    if (::tcgetattr(fd, &tio) != 0) {
        return makeError(ErrorCategory::Fatal,
                         path + " is not a serial port (tcgetattr: " + std::strerror(errno) + ")");
    }
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
    tio.c_cc[VMIN] = 0;
    tio.c_cc[VTIME] = 0;
    const speed_t speed = standardSpeed(baud);
    if (speed != 0) {
        ::cfsetispeed(&tio, speed);
        ::cfsetospeed(&tio, speed);
    }
    if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
        return makeError(ErrorCategory::Fatal,
                         "cannot set raw mode on " + path + ": " + std::strerror(errno));
    }
    if (speed == 0) {
        if (const int e = setLinuxCustomBaud(fd, baud); e != 0) {
            return makeError(ErrorCategory::InvalidArgument, "the driver of " + path + " refuses " +
                                                                 std::to_string(baud) +
                                                                 " baud: " + std::strerror(e));
        }
    }
    ::tcflush(fd, TCIOFLUSH);
    return t;
}

PosixSerialTransport::PosixSerialTransport(int fd, std::string path, std::uint32_t baud)
    : fd_(fd), path_(std::move(path)), baud_(baud) {}

PosixSerialTransport::~PosixSerialTransport() {
    if (fd_ >= 0) {
        ::ioctl(fd_, TIOCNXCL);
        ::close(fd_);
    }
}

std::string PosixSerialTransport::describe() const {
    return "serial " + path_ + " @ " + std::to_string(baud_) + " baud";
}

Error PosixSerialTransport::lost(const char* what, int error_number) const {
    return makeError(ErrorCategory::Disconnected, "serial port " + path_ + " " + what + ": " +
                                                      std::strerror(error_number) +
                                                      " (unplugged? check the cable and reopen)");
}

Result<void> PosixSerialTransport::write(std::span<const std::uint8_t> bytes,
                                         std::chrono::milliseconds timeout) {
    const SteadyTime deadline = SteadyClock::now() + timeout;
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && errno != EAGAIN)
            return lost("write failed", errno);
        pollfd p{fd_, POLLOUT, 0};
        const int r = ::poll(&p, 1, remainingMs(deadline));
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return lost("poll failed", errno);
        if (p.revents & (POLLHUP | POLLERR | POLLNVAL))
            return lost("hung up", EIO);
        if (r == 0 && SteadyClock::now() >= deadline) {
            return makeError(ErrorCategory::Timeout,
                             "serial port " + path_ + " did not take " +
                                 std::to_string(bytes.size() - done) + " bytes in " +
                                 std::to_string(timeout.count()) + " ms (device stalled?)");
        }
    }
    return {};
}

Result<std::size_t> PosixSerialTransport::read(std::span<std::uint8_t> out,
                                               std::chrono::milliseconds timeout) {
    return readOrWake(out, timeout, -1);
}

Result<std::size_t> PosixSerialTransport::readOrWake(std::span<std::uint8_t> out,
                                                     std::chrono::milliseconds timeout,
                                                     int wake_fd) {
    std::array<pollfd, 2> fds{pollfd{fd_, POLLIN, 0}, pollfd{wake_fd, POLLIN, 0}};
    const int r = ::poll(fds.data(), wake_fd >= 0 ? 2 : 1, static_cast<int>(timeout.count()));
    const pollfd& p = fds[0];
    if (r < 0) {
        if (errno == EINTR)
            return std::size_t{0};
        return lost("poll failed", errno);
    }
    if (r == 0 || p.revents == 0)
        return std::size_t{0};  // timed out, or woken by the driver
    if ((p.revents & POLLIN) == 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
        return lost("hung up", EIO);
    }
    const ssize_t n = ::read(fd_, out.data(), out.size());
    if (n > 0)
        return static_cast<std::size_t>(n);
    if (n == 0)
        return lost("reached end of file", EIO);
    if (errno == EAGAIN || errno == EINTR)
        return std::size_t{0};
    return lost("read failed", errno);
}

}  // namespace microsteer::coils
