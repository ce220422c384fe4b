// The CLI steering the simulated microscope through the amplifier emulator over a real
// pseudo-terminal: the amplifier's measured currents drive the simulated world, and every way
// out of the CLI leaves the amplifier at zero.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <csignal>
#include <string>
#include <vector>

#include "support/ChildProcess.h"
#include "support/EmulatorOnPty.h"

namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;
using microsteer::testing::EmulatorOnPty;

std::string allLines(const ChildProcess& p) {
    std::string text;
    for (const std::string& line : p.lines())
        text += line + "\n";
    return text;
}

TEST(CliWithEmulator, SteersThroughTheAmplifierAndLeavesItAtZero) {
    EmulatorOnPty emu;
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--frames", "120", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    std::string output;
    for (const std::string& line : cli.lines())
        output += line + "\n";
    EXPECT_EQ(*status, 0) << output;
    EXPECT_NE(output.find("amplifier"), std::string::npos) << output;
    EXPECT_NE(output.find("field: on"), std::string::npos) << output;
    EXPECT_TRUE(emu.process().waitForLine("armed", 1s));
    EXPECT_TRUE(emu.process().waitForLine("energised", 1s));
    EXPECT_TRUE(emu.process().waitForLine("every coil at zero", 5s));
}

TEST(CliWithEmulator, CtrlCZeroesTheCoilsBeforeExiting) {
    EmulatorOnPty emu;
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--realtime", "--duration", "60",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    ASSERT_TRUE(emu.process().waitForLine("energised", 20s)) << "the coils were never energised";
    const std::size_t before = emu.process().lineCount();
    cli.signal(SIGINT);
    const std::optional<int> status = cli.wait(10s);
    ASSERT_TRUE(status) << "the CLI did not stop on SIGINT";
    EXPECT_EQ(*status, 0);
    EXPECT_TRUE(emu.process().waitForLine("every coil at zero", 5s, before))
        << "the amplifier was not zeroed after SIGINT";
}

// Issue 17: the lab's two firmware, emulated as they run (their loop() ported): the CLI steers
// through each and leaves it at zero; for main2, which never replies, it says nothing is
// confirmed.
class CliWithLabFirmware : public ::testing::TestWithParam<const char*> {};

TEST_P(CliWithLabFirmware, SteersThroughItAndLeavesItAtZero) {
    const std::string protocol = GetParam();
    EmulatorOnPty emu({"--protocol", protocol});
    ChildProcess cli(MICROSTEER_CLI_PATH, {"run", "--coils", emu.coilSpec(), "--protocol", protocol,
                                           "--frames", "120", "--seed", "8", "--select",
                                           "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    const std::string output = allLines(cli);
    EXPECT_EQ(*status, 0) << output;
    EXPECT_NE(output.find("field: on"), std::string::npos) << output;
    EXPECT_EQ(output.find("coil fault"), std::string::npos) << output;
    const bool main2 = protocol == "serialtransfer-main2";
    EXPECT_EQ(output.find("nothing the coils do is confirmed") != std::string::npos, main2)
        << output;
    EXPECT_TRUE(emu.process().waitForLine("energised", 1s)) << emu.allLines();
    EXPECT_TRUE(emu.process().waitForLine("every coil at zero", 5s)) << emu.allLines();
}

INSTANTIATE_TEST_SUITE_P(BothFirmware, CliWithLabFirmware,
                         ::testing::Values("serialtransfer", "serialtransfer-main2"),
                         [](const auto& info) {
                             return std::string(info.param) == "serialtransfer"
                                        ? std::string("MainNewArduino")
                                        : std::string("Main2");
                         });

// Issue 18.3: an amplifier whose own limit (HELLO) is below the configured 2 A is limited to
// it by the loop's limiter; before, the first command above 0.5 A faulted the run.
TEST(CliWithEmulator, AnAmplifierWithASmallerLimitIsLimitedNotFaulted) {
    EmulatorOnPty emu({"--max-current", "0.5"});
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--frames", "120", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"});
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    const std::string output = allLines(cli);
    EXPECT_EQ(*status, 0) << output;
    EXPECT_NE(output.find("field: on"), std::string::npos) << output;
    EXPECT_EQ(output.find("coil fault"), std::string::npos) << output;
    EXPECT_TRUE(emu.process().waitForLine("energised", 1s)) << emu.allLines();
}

// A HELLO of 0 A makes no sense: the CLI refuses the amplifier before arming, and says why.
TEST(CliWithEmulator, ANonsensicalHelloRefusesTheAmplifier) {
    EmulatorOnPty emu({"--hello-max-current-mA", "0"});
    ChildProcess cli("/bin/sh", {"-c", std::string(MICROSTEER_CLI_PATH) + " run --coils tty:" +
                                           emu.ttyPath() + " --frames 30 --arm 2>&1"});
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    const std::string output = allLines(cli);
    EXPECT_NE(*status, 0) << output;
    EXPECT_NE(output.find("refusing the amplifier 'microsteer-emu'"), std::string::npos) << output;
    EXPECT_NE(output.find("0 mA on coil 1"), std::string::npos) << output;
    EXPECT_FALSE(emu.process().waitForLine("armed", 500ms)) << emu.allLines();
}

// Issue 18.5: a run that ends on a fault says so on stderr, with its time and the flags in
// hex, and exits 3; before, each of these exited 0 with nothing on stderr.
struct InjectedFault {
    const char* name;
    std::vector<std::string> emulator_args;
    std::vector<std::string> expected;  // one of them in the fault line
};

bool containsAny(const std::string& text, const std::vector<std::string>& needles) {
    for (const std::string& n : needles) {
        if (text.find(n) != std::string::npos)
            return true;
    }
    return false;
}

class CliFaultExit : public ::testing::TestWithParam<InjectedFault> {};

TEST_P(CliFaultExit, TheRunEndsWithTheFaultOnStderrAndStatus3) {
    EmulatorOnPty emu(GetParam().emulator_args);
    // Far more frames than the run can take before the fault (1 s after it armed).
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--frames", "1000000", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm"},
                     ChildProcess::Stderr::IntoLines);
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the run did not end on the fault";
    std::string output;
    for (const std::string& line : cli.lines())
        output += line + "\n";
    ASSERT_TRUE(WIFEXITED(*status)) << output;
    EXPECT_EQ(WEXITSTATUS(*status), 3) << output;
    const auto fault_line = cli.waitForLine("microsteer-cli run: fault at ", 1s);
    ASSERT_TRUE(fault_line) << output;
    EXPECT_NE(fault_line->find("coil fault"), std::string::npos) << *fault_line;
    EXPECT_TRUE(containsAny(*fault_line, GetParam().expected)) << *fault_line;
    EXPECT_NE(output.find("ended: fault (coil fault)"), std::string::npos) << output;
    EXPECT_NE(output.find("field: off (coil fault)"), std::string::npos) << output;
}

INSTANTIATE_TEST_SUITE_P(
    EmulatorFaults, CliFaultExit,
    ::testing::Values(
        // Each fault comes 1 s after the host armed (--fault-clock arm), not after the
        // emulator started: on a loaded machine the CLI may take seconds to get there.
        InjectedFault{
            "Silence", {"--fault-clock", "arm", "--stall-after", "1"}, {"flags 0x10 (link lost)"}},
        InjectedFault{"EmulatorDeath",
                      {"--fault-clock", "arm", "--disconnect-after", "1"},
                      {"flags 0x10 (link lost)"}},
        // The host hears of it first from the NACK of its next command (0x20, which decimal
        // would print as "0x32"), from the next STATUS (0x1), or from both at once.
        InjectedFault{"OvercurrentOrItsNack",
                      {"--fault-clock", "arm", "--overcurrent-at", "1"},
                      {"flags 0x1 (overcurrent)", "flags 0x20 (protocol error)",
                       "flags 0x21 (overcurrent, protocol error)"}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
