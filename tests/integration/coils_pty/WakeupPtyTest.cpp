// The I/O thread's eventfd: a read on a serial port returns as soon as the driver's wake fd is
// signalled, not at its timeout; and (figure only) how long a safeStop() takes to put zeros on
// a pseudo-terminal, measured on the other side.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "microsteer/coils/OpenAmplifier.h"
#include "microsteer/coils/PosixSerialTransport.h"

namespace {

using namespace std::chrono_literals;
using namespace microsteer;
using namespace microsteer::coils;

// A pseudo-terminal pair: the test holds the master, the code under test opens the slave.
struct Pty {
    int master{-1};
    std::string slave;
    Pty() {
        master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
        if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
            return;
        std::array<char, 128> name{};
        if (::ptsname_r(master, name.data(), name.size()) == 0)
            slave = name.data();
    }
    ~Pty() {
        if (master >= 0)
            ::close(master);
    }
};

TEST(IoWakeup, AReadOnASerialPortReturnsWhenTheWakeFdIsSignalled) {
    Pty pty;
    ASSERT_FALSE(pty.slave.empty());
    auto port = PosixSerialTransport::open(pty.slave, 115200);
    ASSERT_TRUE(port.ok()) << port.error().message;
    const int wake = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    ASSERT_GE(wake, 0);
    std::thread notifier([wake] {
        std::this_thread::sleep_for(100ms);
        const std::uint64_t one = 1;
        EXPECT_EQ(::write(wake, &one, sizeof one), static_cast<ssize_t>(sizeof one));
    });
    std::array<std::uint8_t, 64> buf{};
    const auto start = std::chrono::steady_clock::now();
    const auto r = port.value()->readOrWake(buf, 20s, wake);
    const auto waited = std::chrono::steady_clock::now() - start;
    notifier.join();
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(*r, 0u);
    EXPECT_LT(waited, 10s) << "it waited for its timeout instead of the wake fd";
    ::close(wake);
}

// main2 never replies, so the test's end of the pty needs to answer nothing.
TEST(IoWakeup, StopLatencyOnAPseudoTerminalFigure) {
    Pty pty;
    ASSERT_FALSE(pty.slave.empty());
    auto spec = AmplifierSpec::fromStrings("tty:" + pty.slave, "serialtransfer-main2", 0);
    ASSERT_TRUE(spec.ok());
    spec.value().options.io_thread_priority = 0;
    auto driver = openAmplifierDriver(spec.value());
    ASSERT_TRUE(driver.ok()) << driver.error().message;
    AmplifierDriver& d = *driver.value();
    const serialtransfer::Layout layout = serialtransfer::Layout::main2();
    serialtransfer::Decoder decoder;
    // Reads the master until a command whose Bx slot satisfies `wanted`; its arrival time.
    const auto until = [&](auto wanted) -> std::optional<std::chrono::steady_clock::time_point> {
        const auto give_up = std::chrono::steady_clock::now() + 2s;
        std::array<std::uint8_t, 512> buf{};
        while (std::chrono::steady_clock::now() < give_up) {
            pollfd p{pty.master, POLLIN, 0};
            if (::poll(&p, 1, 10) <= 0)
                continue;
            const ssize_t n = ::read(pty.master, buf.data(), buf.size());
            const auto at = std::chrono::steady_clock::now();
            std::vector<serialtransfer::Packet> packets;
            if (n > 0)
                decoder.feed(std::span(buf.data(), static_cast<std::size_t>(n)), packets);
            for (const auto& packet : packets) {
                const auto v = serialtransfer::decodeCommandPayload(layout, packet.payload);
                if (v && wanted((*v)[static_cast<std::size_t>(serialtransfer::Field::Bx)]))
                    return at;
            }
        }
        return std::nullopt;
    };
    std::vector<double> latencies_ms;
    for (int k = 0; k < 30; ++k) {
        ASSERT_TRUE(d.arm().ok());
        ASSERT_TRUE(d.apply({1.0, 1.0, 0, 0, 0, 0}).ok());
        ASSERT_TRUE(until([](float bx) { return bx > 0.0f; }));
        std::this_thread::sleep_for(std::chrono::milliseconds(3 + k % 7));
        const auto stop = std::chrono::steady_clock::now();
        d.safeStop();
        const auto zero = until([](float bx) { return bx == 0.0f; });
        ASSERT_TRUE(zero) << "no zeros on the wire after the stop";
        latencies_ms.push_back(std::chrono::duration<double, std::milli>(*zero - stop).count());
    }
    std::sort(latencies_ms.begin(), latencies_ms.end());
    std::printf("[figures] safeStop -> zeros read on the pty: median %.3f ms, max %.3f ms (%zu)\n",
                latencies_ms[latencies_ms.size() / 2], latencies_ms.back(), latencies_ms.size());
}

}  // namespace
