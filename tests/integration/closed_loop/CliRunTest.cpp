// microsteer-cli as a process: flags, errors and exit codes.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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

TEST(CliRun, RunsTheSimulatedMicroscopeAndPrintsStatistics) {
    const Outcome o = runCli("run --source sim --frames 20 --seed 3");
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("frames: 20"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("achieved fps"), std::string::npos);
    EXPECT_NE(o.output.find("dropped frames: 0"), std::string::npos);
}

TEST(CliRun, AScriptedSessionSelectsTargetsAndArms) {
    // The robot starts at the centre of the 1280x1024 view; the target is 40 um to its right.
    const Outcome o =
        runCli("run --frames 150 --seed 4 --select 639.5,511.5 --target 260.7,176.4 --arm");
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("robot: tracking"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("field: on"), std::string::npos) << o.output;
}

TEST(CliRun, WritesTheFramesItProcessed) {
    const auto path = std::filesystem::temp_directory_path() / "microsteer_cli_frames.avi";
    std::filesystem::remove(path);
    const Outcome o = runCli("run --frames 12 --write-frames " + path.string());
    EXPECT_EQ(o.status, 0) << o.output;
    ASSERT_TRUE(std::filesystem::exists(path));
    EXPECT_GT(std::filesystem::file_size(path), 10000u);
    std::filesystem::remove(path);
}

TEST(CliRun, RecordsAnnotatedVideoTelemetryTracksAndSidecar) {
    const auto folder = std::filesystem::temp_directory_path() / "microsteer_cli_record";
    std::filesystem::remove_all(folder);
    const Outcome o = runCli(
        "run --frames 40 --seed 5 --select 639.5,511.5 --target 260.7,176.4 "
        "--arm --record " +
        folder.string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("recorded: 40 frames, 0 dropped"), std::string::npos) << o.output;
    int videos = 0, sidecars = 0, telemetry_rows = -1;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        const std::string name = entry.path().filename().string();
        if (name.ends_with("-annotated.mkv"))
            ++videos;
        if (name.ends_with(".json"))
            ++sidecars;
        if (name.ends_with("-telemetry.csv")) {
            std::ifstream in(entry.path());
            std::string line;
            while (std::getline(in, line))
                ++telemetry_rows;  // minus the header
        }
    }
    EXPECT_EQ(videos, 1);
    EXPECT_EQ(sidecars, 1);
    EXPECT_EQ(telemetry_rows, 40);  // one row per frame
    std::filesystem::remove_all(folder);
}

TEST(CliRun, TheRealTimeLoopLogsEveryFrameItProcessed) {
    // --realtime runs the threaded loop (capture thread + loop thread) instead of lockstep; its
    // frame observer must feed the recorder just as the lockstep runner does.
    const auto folder = std::filesystem::temp_directory_path() / "microsteer_cli_realtime_log";
    std::filesystem::remove_all(folder);
    const Outcome o = runCli("run --realtime --frames 30 --seed 5 --log " + folder.string());
    ASSERT_EQ(o.status, 0) << o.output;
    int telemetry_rows = -1;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        if (!entry.path().filename().string().ends_with("-telemetry.csv"))
            continue;
        std::ifstream in(entry.path());
        std::string line;
        while (std::getline(in, line))
            ++telemetry_rows;  // minus the header
    }
    // The loop may process a frame or two more than asked before the main thread stops it.
    EXPECT_GE(telemetry_rows, 30) << o.output;
    EXPECT_LE(telemetry_rows, 33) << o.output;
    std::filesystem::remove_all(folder);
}

TEST(CliRun, WithRealtimeARecordingPlaysAtItsFrameRateAndEveryFrameIsCounted) {
    const auto video = std::filesystem::temp_directory_path() / "microsteer_cli_paced.avi";
    std::filesystem::remove(video);
    ASSERT_EQ(runCli("run --frames 15 --write-frames " + video.string()).status, 0);
    const Outcome o = runCli("run --realtime --source file:" + video.string());
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("played at its frame rate"), std::string::npos) << o.output;
    // Every one of the file's frames is counted, processed or dropped (a loaded machine may
    // make the loop miss one; the capture slot counts it); the end-of-stream snapshot is not
    // a frame.
    const auto frames_at = o.output.find("\nframes: ");
    const auto dropped_at = o.output.find("\ndropped frames: ");
    ASSERT_NE(frames_at, std::string::npos) << o.output;
    ASSERT_NE(dropped_at, std::string::npos) << o.output;
    EXPECT_EQ(
        std::stoi(o.output.substr(frames_at + 9)) + std::stoi(o.output.substr(dropped_at + 17)), 15)
        << o.output;
    // Paced at the file's 30 fps: a busy machine can only make it slower; unpaced it runs at
    // hundreds of frames per second.
    const auto at = o.output.find("achieved fps: ");
    ASSERT_NE(at, std::string::npos) << o.output;
    EXPECT_LT(std::stod(o.output.substr(at + 14)), 36.0) << o.output;
    std::filesystem::remove(video);
}

TEST(CliRun, ARawRecordingReplaysAsASource) {
    const auto folder = std::filesystem::temp_directory_path() / "microsteer_cli_replay";
    std::filesystem::remove_all(folder);
    ASSERT_EQ(runCli("run --frames 25 --record " + folder.string() + " --raw").status, 0);
    std::filesystem::path raw;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        if (entry.path().filename().string().ends_with("-raw.mkv"))
            raw = entry.path();
    ASSERT_FALSE(raw.empty());
    // Re-tracked offline: every recorded frame comes back, then the end of the source.
    const Outcome o = runCli("run --source replay:" + raw.string() + " --frames 1000");
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("frames: 25"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("end of the source"), std::string::npos) << o.output;
    // Offline: at once.
    EXPECT_EQ(o.output.find("played at its frame rate"), std::string::npos) << o.output;
    // Watched in real time, the replay is paced at its frames' recorded times once, by the
    // pacer of every recorded source (it used to be paced by itself and by that pacer too).
    const Outcome paced =
        runCli("run --source replay:" + raw.string() + " --frames 1000 --realtime");
    EXPECT_EQ(paced.status, 0) << paced.output;
    // The threaded loop keeps the newest frame: on a busy machine some may be replaced before
    // the loop takes them, and are counted. None is lost uncounted.
    const auto number_after = [&](const std::string& label) {
        const auto at = paced.output.find("\n" + label);
        return at == std::string::npos ? -1 : std::stoi(paced.output.substr(at + 1 + label.size()));
    };
    EXPECT_EQ(number_after("frames: ") + number_after("dropped frames: "), 25) << paced.output;
    const auto pacer = paced.output.find("played at its frame rate");
    ASSERT_NE(pacer, std::string::npos) << paced.output;
    EXPECT_EQ(paced.output.find("played at its frame rate", pacer + 1), std::string::npos)
        << paced.output;
    // The threaded loop reports the whole run's timing: the largest gap between two processed
    // frames, at least one frame interval when frames came one by one.
    const auto gap_at = paced.output.find("largest gap between processed frames: ");
    ASSERT_NE(gap_at, std::string::npos) << paced.output;
    EXPECT_NE(paced.output.find("whole run: p99.9 "), std::string::npos) << paced.output;
    std::filesystem::remove_all(folder);
}

TEST(CliRun, SavesAnAnnotatedSnapshotAtNativeResolution) {
    const auto png = std::filesystem::temp_directory_path() / "microsteer_cli_snapshot.png";
    std::filesystem::remove(png);
    const Outcome o = runCli(
        "run --frames 30 --select 639.5,511.5 --target 260.7,176.4 --arm "
        "--snapshot " +
        png.string());
    ASSERT_EQ(o.status, 0) << o.output;
    std::ifstream in(png, std::ios::binary);
    std::array<unsigned char, 24> header{};
    in.read(reinterpret_cast<char*>(header.data()), header.size());
    ASSERT_TRUE(in) << "no PNG written";
    EXPECT_EQ(header[1], 'P');
    EXPECT_EQ(header[2], 'N');
    // IHDR width and height, big-endian: the camera's 1280x1024, not a screen grab.
    const auto be32 = [&](int at) {
        return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
    };
    EXPECT_EQ(be32(16), 1280);
    EXPECT_EQ(be32(20), 1024);
    std::filesystem::remove(png);
}

TEST(CliRun, AnUnwritableRecordingFolderIsAnError) {
    const Outcome o = runCli("run --frames 5 --record /proc/microsteer-cannot-write-here");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_NE(o.output.find("/proc/microsteer-cannot-write-here"), std::string::npos) << o.output;
}

TEST(CliRun, BadFlagsAndValuesAreOneLineErrorsWithStatusTwo) {
    for (const char* args :
         {"run --frobnicate", "run --frames ten", "run --frames -3", "run --controller fast",
          "run --select 1", "nosuchcommand", "trials --task swim", "trials --trials 0",
          "trials --world pretty", "run --world pretty", "realism --frames 0"}) {
        const Outcome o = runCli(args);
        EXPECT_EQ(o.status, 2) << args << ": " << o.output;
        EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1)
            << args << ": " << o.output;
    }
}

// A path file saved on Windows ends its lines in CRLF: every point counts, the first one too
// (it was taken for a header and dropped, and the next line was refused).
TEST(CliRun, APathFileWithCrlfLineEndsIsReadWhole) {
    const auto file = std::filesystem::temp_directory_path() / "microsteer_cli_path_crlf.csv";
    std::ofstream(file, std::ios::binary) << "260.7,176.4\r\n280.7,176.4\r\n";
    const Outcome o = runCli("run --frames 3 --select 639.5,511.5 --path " + file.string());
    EXPECT_EQ(o.status, 0) << o.output;
    std::filesystem::remove(file);
}

// Only a first line that is words can be a header: a mistyped first point is an error naming
// the file and the line, not a header that silently drops that point.
TEST(CliRun, AGarbledFirstPathLineIsAnErrorNamingFileAndLine) {
    const auto file = std::filesystem::temp_directory_path() / "microsteer_cli_path_garbled.csv";
    std::ofstream(file) << "26O.7,176.4\n280.7,176.4\n300.7,176.4\n";
    const Outcome o = runCli("run --frames 3 --path " + file.string());
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find(file.string() + ":1:"), std::string::npos) << o.output;
    std::filesystem::remove(file);
}

TEST(CliRun, AMissingSourceIsNamedWithStatusOne) {
    const Outcome o = runCli("run --source file:/nonexistent/run.avi --frames 5");
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_NE(o.output.find("/nonexistent/run.avi"), std::string::npos) << o.output;
}

TEST(CliRun, RunsOnAravisFakeGenicamCamera) {
    // Closed-loop-free: the GenICam path end to end, through Aravis's simulated camera.
    const Outcome o = runCli("run --source genicam:fake --frames 100");
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("GenICam"), std::string::npos) << o.output;
    // A live camera runs on the threaded loop, which may process a frame or two more while
    // the CLI stops it.
    const auto at = o.output.find("frames: ");
    ASSERT_NE(at, std::string::npos) << o.output;
    const int frames = std::stoi(o.output.substr(at + 8));
    EXPECT_GE(frames, 100);
    EXPECT_LE(frames, 103);
}

TEST(CliRun, HelpDocumentsEveryFlag) {
    const Outcome o = runCli("run --help");
    EXPECT_EQ(o.status, 0);
    for (const char* flag : {"--source", "--frames", "--duration", "--seed", "--write-frames",
                             "--select", "--target", "--path", "--controller", "--arm", "--coils"})
        EXPECT_NE(o.output.find(flag), std::string::npos) << flag;
}

TEST(CliTrials, JsonSummaryHasTheDocumentedKeys) {
    const Outcome o = runCli("trials --task target --trials 1 --seed 7 --distance-um 40 --json");
    ASSERT_EQ(o.status, 0) << o.output;
    for (const char* key : {"\"success_rate\"", "\"time_ratio_median\"", "\"time_ratio_p90\"",
                            "\"hold_radius_um_median\"", "\"path_rms_um\":null",
                            "\"latency_ms_median\"", "\"latency_ms_p99\""})
        EXPECT_NE(o.output.find(key), std::string::npos) << key << " in " << o.output;
}

TEST(CliTrials, WorldRealisticIsInTheSummary) {
    const Outcome o = runCli(
        "trials --world realistic --task target --trials 1 --seed 7 --distance-um 40 --json");
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("\"world\":\"realistic\""), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("\"success_rate\":1.0"), std::string::npos) << o.output;
}

TEST(CliTrials, ProgressOnlyOnATerminalAndPerTrialLinesWithVerbose) {
    // Piped (not a terminal): no progress line at all, so logs stay clean.
    const Outcome piped = runCli("trials --trials 2 --seed 7 --distance-um 30 --verbose");
    ASSERT_EQ(piped.status, 0) << piped.output;
    EXPECT_EQ(piped.output.find('\r'), std::string::npos) << piped.output;
    EXPECT_NE(piped.output.find("trial 0 (seed 7): "), std::string::npos) << piped.output;
    EXPECT_NE(piped.output.find("trial 1 (seed 8): "), std::string::npos) << piped.output;
    // On a terminal (script(1) gives the command a pseudo-terminal): one updating line with
    // the count, the rate and the time left, erased at the end.
    if (std::system("command -v script >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "script(1) is not installed";
    const std::string command = "script -qfec '" + std::string(MICROSTEER_CLI_PATH) +
                                " trials --trials 2 --seed 7 --distance-um 30' /dev/null";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string tty;
    std::array<char, 4096> buffer{};
    while (fgets(buffer.data(), buffer.size(), pipe))
        tty += buffer.data();
    ASSERT_EQ(pclose(pipe), 0) << tty;
    EXPECT_NE(tty.find("\rtrials  "), std::string::npos) << tty;
    EXPECT_NE(tty.find("/2  "), std::string::npos) << tty;
    EXPECT_NE(tty.find(" left"), std::string::npos) << tty;
    EXPECT_NE(tty.find("success rate"), std::string::npos) << tty;
}

}  // namespace
