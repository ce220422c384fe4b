// The CLI steering the simulated microscope through the amplifier emulator over a real
// pseudo-terminal: the amplifier's measured currents drive the simulated world, and every way
// out of the CLI leaves the amplifier at zero.

#include <gtest/gtest.h>

#include <csignal>
#include <string>

#include "ChildProcess.h"

namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;

struct Emulator {
    ChildProcess process{MICROSTEER_EMULATOR_EXE, {}};
    std::string pty;
    Emulator() {
        if (process.waitForLine("/dev/", 10s))
            pty = process.lines().front();
    }
};

TEST(CliWithEmulator, SteersThroughTheAmplifierAndLeavesItAtZero) {
    Emulator emu;
    ASSERT_FALSE(emu.pty.empty()) << "the emulator printed no pty path";
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", "tty:" + emu.pty, "--frames", "120", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    std::string output;
    for (const std::string& line : cli.lines())
        output += line + "\n";
    EXPECT_EQ(*status, 0) << output;
    EXPECT_NE(output.find("amplifier"), std::string::npos) << output;
    EXPECT_NE(output.find("field: on"), std::string::npos) << output;
    EXPECT_TRUE(emu.process.waitForLine("armed", 1s));
    EXPECT_TRUE(emu.process.waitForLine("energised", 1s));
    EXPECT_TRUE(emu.process.waitForLine("every coil at zero", 5s));
}

TEST(CliWithEmulator, CtrlCZeroesTheCoilsBeforeExiting) {
    Emulator emu;
    ASSERT_FALSE(emu.pty.empty());
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", "tty:" + emu.pty, "--realtime", "--duration", "60",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    ASSERT_TRUE(emu.process.waitForLine("energised", 20s)) << "the coils were never energised";
    const std::size_t before = emu.process.lineCount();
    cli.signal(SIGINT);
    const std::optional<int> status = cli.wait(10s);
    ASSERT_TRUE(status) << "the CLI did not stop on SIGINT";
    EXPECT_EQ(*status, 0);
    EXPECT_TRUE(emu.process.waitForLine("every coil at zero", 5s, before))
        << "the amplifier was not zeroed after SIGINT";
}

}  // namespace
