#include "IoWakeup.h"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdint>

namespace microsteer::coils {

IoWakeup::IoWakeup() : fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

IoWakeup::~IoWakeup() {
    if (fd_ >= 0)
        ::close(fd_);
}

void IoWakeup::notify() noexcept {
    if (fd_ < 0)
        return;
    const std::uint64_t one = 1;
    // A full counter (2^64 - 2 notifications unread) is still readable: nothing is lost.
    [[maybe_unused]] const ssize_t n = ::write(fd_, &one, sizeof one);
}

void IoWakeup::drain() noexcept {
    if (fd_ < 0)
        return;
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t n = ::read(fd_, &count, sizeof count);
}

}  // namespace microsteer::coils
