// microsteer-cli as a bounded child process on absurd input (issue 18.4): each input here once
// crashed the CLI or hung it beyond SIGINT and SIGTERM. Every run is bounded, so a regression
// fails the test instead of hanging the suite; each must end as a usage error (exit 2) that
// names what is wrong.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/ChildProcess.h"

namespace {

// Generous: a refused input returns in milliseconds; a hang would never return.
constexpr std::chrono::seconds kBound{60};

struct Outcome {
    bool finished{false};
    int exit_code{-1};   // -1 when killed by a signal
    int signal{0};       // the signal that ended it, 0 if it exited
    std::string output;  // stdout and stderr
};

std::string quoted(const std::string& arg) {
    std::string q = "'";
    for (char c : arg)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// Runs the CLI with these arguments for at most kBound; a run still going then is killed
// (SIGKILL: the hangs this file guards against ignored SIGTERM).
Outcome runBounded(const std::vector<std::string>& args) {
    std::string command = "exec " + quoted(MICROSTEER_CLI_PATH);
    for (const std::string& a : args)
        command += " " + quoted(a);
    command += " 2>&1";
    microsteer::testing::ChildProcess child("/bin/sh", {"-c", command});
    Outcome o;
    const std::optional<int> status = child.wait(kBound);
    if (!status) {
        child.signal(SIGKILL);
        (void)child.wait(std::chrono::seconds(10));
    }
    // The reader sees end of file once the child is gone.
    (void)child.waitForLine("\x01never", std::chrono::seconds(5));
    for (const std::string& line : child.lines())
        o.output += line + "\n";
    if (!status)
        return o;
    o.finished = true;
    if (WIFEXITED(*status))
        o.exit_code = WEXITSTATUS(*status);
    if (WIFSIGNALED(*status))
        o.signal = WTERMSIG(*status);
    return o;
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
    // One name per test process: ctest runs these tests side by side, each in its own process.
    const auto path = std::filesystem::temp_directory_path() /
                      ("microsteer_absurd_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path) << text;
    return path;
}

// A usage error within the bound, naming every one of `names`.
void expectUsageErrorNaming(const Outcome& o, const std::vector<std::string>& names,
                            const std::string& what) {
    ASSERT_TRUE(o.finished) << what << ": still running after " << kBound.count() << " s (a hang)\n"
                            << o.output;
    EXPECT_EQ(o.signal, 0) << what << ": killed by signal " << o.signal << "\n" << o.output;
    EXPECT_EQ(o.exit_code, 2) << what << "\n" << o.output;
    for (const std::string& name : names)
        EXPECT_NE(o.output.find(name), std::string::npos)
            << what << ": the error does not name '" << name << "'\n"
            << o.output;
}

TEST(CliAbsurdInput, AFrameRateOf1e300IsRefusedNotSimulatedForever) {
    expectUsageErrorNaming(runBounded({"run", "--fps", "1e-300", "--frames", "3"}),
                           {"--fps", "fps is 1e-300", "0.1 .. 10000 fps"}, "--fps 1e-300");
}

TEST(CliAbsurdInput, SettingsThatHungTheSimulatorOrTheDetectorAreRefused) {
    struct Case {
        std::string json;
        std::vector<std::string> names;
    };
    const std::vector<Case> cases{
        {R"({"simulation": {"fps": 1e-300}})", {"simulation.fps", "1e-300"}},
        {R"({"simulation": {"fps": 0.01, "internal_step_s": 1e-6}})", {"simulation.fps", "0.01"}},
        // Each value in range, together 10^7 integration steps per frame.
        {R"({"simulation": {"fps": 0.1, "internal_step_s": 1e-6}})",
         {"simulation.internal_step_s", "simulation.fps"}},
        // Each value in range, together 2e11 particle-pair checks per frame (minutes each).
        {R"({"simulation": {"fps": 1, "internal_step_s": 1e-5, "distractor_count": 1000,
                            "debris_count": 1000}})",
         {"simulation.distractor_count", "simulation.debris_count"}},
        {R"({"detector": {"diameter_um": 1e6}})", {"detector.diameter_um", "1000000"}},
        {R"({"detector": {"diameter_px": 1e9}})", {"detector.diameter_px", "1000000000"}},
    };
    for (const Case& c : cases) {
        const auto file = writeTemp("settings.json", c.json);
        expectUsageErrorNaming(runBounded({"run", "--config", file.string(), "--frames", "3"}),
                               c.names, c.json);
        std::filesystem::remove(file);
    }
}

TEST(CliAbsurdInput, AnEndlessConfigFileIsRefusedByName) {
    expectUsageErrorNaming(runBounded({"run", "--config", "/dev/zero", "--frames", "3"}),
                           {"/dev/zero"}, "--config /dev/zero");
}

TEST(CliAbsurdInput, APathPointFarOutsideTheViewIsAnErrorNamingItNotACrash) {
    const auto path = writeTemp("path.csv", "100,100\n1e12,100\n");
    for (const bool realtime : {false, true}) {
        std::vector<std::string> args{"run",         "--frames", "5",           "--select",
                                      "639.5,511.5", "--path",   path.string(), "--arm"};
        if (realtime)
            args.push_back("--realtime");
        expectUsageErrorNaming(runBounded(args), {"1e+12", "field of view"},
                               realtime ? "--path, --realtime" : "--path");
    }
    const Outcome target =
        runBounded({"run", "--frames", "5", "--select", "639.5,511.5", "--target", "-5e9,10"});
    expectUsageErrorNaming(target, {"-5e+09", "field of view"}, "--target");
    std::filesystem::remove(path);
}

TEST(CliAbsurdInput, MalformedDeviceSpecsAreUsageErrors) {
    const std::vector<std::vector<std::string>> cases{
        {"--source", "nonsense"}, {"--source", ""},        {"--source", "file:"},
        {"--source", "replay:"},  {"--coils", "nonsense"}, {"--coils", ""},
        {"--coils", "usb:zz"},    {"--coils", "tty:"},     {"--protocol", "bogus"},
    };
    for (const auto& flags : cases) {
        std::vector<std::string> args{"run", "--frames", "3"};
        args.insert(args.end(), flags.begin(), flags.end());
        const Outcome o = runBounded(args);
        expectUsageErrorNaming(o, {flags[0].substr(2)}, flags[0] + " '" + flags[1] + "'");
        // One line, like a bad flag.
        EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << o.output;
    }
}

TEST(CliAbsurdInput, NonsenseSettingsValuesAreUsageErrorsNamingKeyValueAndRange) {
    struct Case {
        std::string json;
        std::vector<std::string> names;
    };
    const std::vector<Case> cases{
        {R"({"control": {"field_magnitude_mT": -1}})", {"control.field_magnitude_mT", "-1"}},
        {R"({"simulation": {"seed": -1}})", {"simulation.seed", "-1"}},
        {R"({"microsteer_settings_version": 99})", {"microsteer_settings_version", "99"}},
        {R"({"simulation": {"width_px": -640}})", {"simulation.width_px", "-640", "16"}},
        {R"({"source": {"um_per_px": -0.3}})", {"source.um_per_px", "-0.3"}},
        {R"({"simulation": {"speed_um_s": 1e300}})", {"simulation.speed_um_s", "1e+300"}},
    };
    for (const Case& c : cases) {
        const auto file = writeTemp("settings.json", c.json);
        expectUsageErrorNaming(runBounded({"run", "--config", file.string(), "--frames", "3"}),
                               c.names, c.json);
        std::filesystem::remove(file);
    }
}

}  // namespace
