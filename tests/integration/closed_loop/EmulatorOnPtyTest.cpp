// The shared fixture of the tests that drive the amplifier emulator over a real pseudo-terminal:
// it starts the emulator, knows its tty, kills and reaps it when it goes, and says why when the
// emulator does not start.

#include <gtest/gtest.h>

#include <signal.h>

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "support/EmulatorOnPty.h"

namespace microsteer::testing {
namespace {

using namespace std::chrono_literals;

TEST(EmulatorOnPty, StartsOnATtyAndIsKilledAndReapedWhenItGoes) {
    pid_t pid = -1;
    {
        EmulatorOnPty emu({"--max-current", "0.5"});
        EXPECT_TRUE(emu.ttyPath().starts_with("/dev/")) << emu.ttyPath();
        EXPECT_TRUE(std::filesystem::exists(emu.ttyPath())) << emu.ttyPath();
        EXPECT_EQ(emu.coilSpec(), "tty:" + emu.ttyPath());
        EXPECT_TRUE(emu.process().waitForLine("ready:", 5s)) << emu.allLines();
        EXPECT_EQ(emu.count("ready:"), 1u);
        EXPECT_TRUE(emu.lineOf("ready:"));
        pid = emu.process().pid();
        ASSERT_EQ(::kill(pid, 0), 0) << "not running";
    }
    // Reaped: the process id no longer names a process (not even a zombie).
    EXPECT_EQ(::kill(pid, 0), -1);
    EXPECT_EQ(errno, ESRCH);
}

TEST(EmulatorOnPty, AnEmulatorThatDoesNotStartIsAnErrorSayingWhy) {
    try {
        EmulatorOnPty emu({"--no-such-flag", "1"});
        FAIL() << "started on " << emu.ttyPath();
    } catch (const std::runtime_error& e) {
        const std::string why = e.what();
        EXPECT_NE(why.find("--no-such-flag 1: did not start"), std::string::npos) << why;
        EXPECT_NE(why.find("unknown flag --no-such-flag"), std::string::npos) << why;
        EXPECT_NE(why.find("exited"), std::string::npos) << why;
    }
}

}  // namespace
}  // namespace microsteer::testing
