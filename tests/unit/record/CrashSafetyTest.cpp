// Kill -9 a process in the middle of a recording and check what survives on disk.

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <string>

#include "RecordTestSupport.h"
#include "microsteer/record/CsvTable.h"

namespace microsteer::record {
namespace {

// Runs the child for `run_for`, kills it with SIGKILL and returns the last number of frames it
// reported written (-1 if it reported nothing).
long long runAndKill(const std::filesystem::path& folder, std::chrono::milliseconds run_for) {
    int out[2];
    if (pipe(out) != 0)
        return -1;
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(out[1], STDOUT_FILENO);
        close(out[0]);
        close(out[1]);
        execl(MICROSTEER_RECORD_CRASH_CHILD, MICROSTEER_RECORD_CRASH_CHILD, folder.c_str(), "crash",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    close(out[1]);
    long long last = -1;
    std::string pending;
    const auto deadline = SteadyClock::now() + run_for;
    while (SteadyClock::now() < deadline) {
        pollfd p{out[0], POLLIN, 0};
        if (poll(&p, 1, 20) <= 0)
            continue;
        char buf[256];
        const ssize_t n = read(out[0], buf, sizeof buf);
        if (n <= 0)
            break;
        pending.append(buf, static_cast<std::size_t>(n));
        std::size_t nl;
        while ((nl = pending.find('\n')) != std::string::npos) {
            last = std::stoll(pending.substr(0, nl));
            pending.erase(0, nl + 1);
        }
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    close(out[0]);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child ended on its own";
    return last;
}

TEST(CrashSafety, MjpegAviAndCsvsSurviveKillMinus9UpToTheLastSecond) {
    test::TempFolder dir("crash");
    const long long written = runAndKill(dir.path(), std::chrono::milliseconds(2000));
    // 2 s at 30 fps, minus start-up; fewer than 30 means the child hardly ran.
    ASSERT_GT(written, 30) << "the child did not record (see its stderr)";

    // What survives: the stream up to FFmpeg's 32 KiB write buffer, decodable without the index
    // the muxer writes only at the end. "Up to its last second": at most 30 frames lost.
    for (const char* name : {"crash-annotated.avi", "crash-raw.avi"}) {
        cv::VideoCapture cap((dir.path() / name).string(), cv::CAP_FFMPEG);
        ASSERT_TRUE(cap.isOpened()) << name << " is unreadable after kill -9";
        cv::Mat f, grey;
        int n = 0;
        double last_bar = -1.0;
        while (cap.read(f)) {
            cv::cvtColor(f, grey, cv::COLOR_BGR2GRAY);
            last_bar = test::barColumn(grey);
            ++n;
        }
        EXPECT_GE(n, written - 30) << name;
        // The recorder may have written up to one frame past the last report.
        EXPECT_LE(n, written + 2) << name;
        // The last decodable frame is the one of its index, not a damaged or stale one.
        ASSERT_GT(n, 0);
        EXPECT_NEAR(last_bar, test::barColumn(test::syntheticImage(n - 1, {640, 480})), 1.0)
            << name;
        std::printf("[ measured ] %s: %d of %lld written frames decodable after kill -9\n", name, n,
                    written);
    }

    // The CSVs: flushed every 0.5 s, so at most ~15 rows are lost; every surviving row is whole
    // (CsvTable rejects a row with the wrong cell count and ignores a final cut line).
    auto telemetry = CsvTable::read(dir.path() / "crash-telemetry.csv");
    ASSERT_TRUE(telemetry) << telemetry.error().message;
    EXPECT_GE(static_cast<long long>(telemetry->rows()), written - 30);
    EXPECT_LE(static_cast<long long>(telemetry->rows()), written + 2);
    const auto frame = telemetry->column("frame");
    ASSERT_TRUE(frame);
    for (std::size_t r = 0; r < telemetry->rows(); ++r) {
        ASSERT_EQ(telemetry->number(r, *frame), static_cast<double>(r));
    }
    auto tracks = CsvTable::read(dir.path() / "crash-tracks.csv");
    ASSERT_TRUE(tracks) << tracks.error().message;
    EXPECT_GE(static_cast<long long>(tracks->rows()), written - 30);
    std::printf("[ measured ] telemetry rows %zu, tracks rows %zu of %lld written frames\n",
                telemetry->rows(), tracks->rows(), written);
}

}  // namespace
}  // namespace microsteer::record
