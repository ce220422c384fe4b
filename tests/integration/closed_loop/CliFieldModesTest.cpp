// microsteer-cli run --mode ...: each mode's options, their usage errors (exit 2), and a
// scripted run played to its end.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Outcome {
    int status{-1};
    std::string output;  // stdout and stderr
};

Outcome runCli(const std::string& arguments) {
    const std::string command = std::string(MICROSTEER_CLI_PATH) + " " + arguments + " 2>&1";
    Outcome o;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe)
        return o;
    std::array<char, 4096> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe))
        o.output += buffer.data();
    const int raw = pclose(pipe);
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return o;
}

std::filesystem::path freshFolder(const std::string& name) {
    const auto folder =
        std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    return folder;
}

void expectUsageError(const std::string& arguments, const std::string& message) {
    const Outcome o = runCli(arguments);
    EXPECT_EQ(o.status, 2) << arguments << "\n" << o.output;
    EXPECT_NE(o.output.find(message), std::string::npos) << arguments << "\n" << o.output;
}

TEST(CliFieldModes, EachMistakeIsAUsageErrorThatSaysWhatIsWrong) {
    expectUsageError("run --mode spin", "--mode must be one of closed-loop, manual, rolling");
    expectUsageError("run --mode manual --rolling-frequency-hz 2",
                     "--rolling-frequency-hz goes with --mode rolling or closed-loop-rolling");
    expectUsageError("run --mode closed-loop-rolling --rolling-alpha-deg 10",
                     "--rolling-alpha-deg goes with --mode rolling");
    expectUsageError("run --mode scripted", "--mode scripted needs --script");
    expectUsageError("run --mode rolling --rolling-psi-deg 120", "rolling_psi_deg is 120");
    expectUsageError("run --mode rolling --rolling-frequency-hz 20",
                     "a rolling frequency of 20 Hz needs more than 40 frames per second");
    const auto folder = freshFolder("microsteer-cli-field-script-error");
    const auto script = folder / "bad.csv";
    std::ofstream(script) << "0,uniform,1,0,0\n1,roll,2,1,0\n2,end\n";
    expectUsageError("run --mode scripted --script " + script.string(),
                     "bad.csv line 2: unknown action 'roll'");
    std::filesystem::remove_all(folder);
}

TEST(CliFieldModes, AScriptedRunPlaysItsScriptAndEndsWithTheFieldOff) {
    const auto folder = freshFolder("microsteer-cli-field-script");
    const auto script = folder / "steps.csv";
    std::ofstream(script) << "t_s,action\n0,uniform,1,0,0\n0.5,rolling,1.5,1,90\n1.5,end\n";
    const Outcome o = runCli("run --mode scripted --script " + script.string() +
                             " --arm --frames 1000 --log " + (folder / "log").string());
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("ended: script ended"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("field: off (script ended)"), std::string::npos) << o.output;
    // 1.5 s at 30 fps, not the 1000 frames asked.
    EXPECT_NE(o.output.find("frames: 4"), std::string::npos) << o.output;

    std::filesystem::path csv;
    for (const auto& entry : std::filesystem::directory_iterator(folder / "log")) {
        if (entry.path().string().ends_with("-telemetry.csv"))
            csv = entry.path();
    }
    ASSERT_FALSE(csv.empty());
    std::ifstream in(csv);
    std::string header;
    std::getline(in, header);
    EXPECT_NE(header.find(",field_mode,rolling_alpha_deg,rolling_frequency_Hz"), std::string::npos);
    std::string line;
    int rolling_rows = 0;
    std::string last;
    while (std::getline(in, line)) {
        if (line.find(",scripted,90,1") != std::string::npos)
            ++rolling_rows;
        last = line;
    }
    EXPECT_GT(rolling_rows, 20);  // 1 s of rolling at 30 fps, alpha 90 and 1 Hz recorded
    EXPECT_NE(last.find("script ended"), std::string::npos) << last;
    std::filesystem::remove_all(folder);
}

}  // namespace
