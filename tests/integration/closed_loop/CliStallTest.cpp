// Issue 18: a frame source that stops delivering must not keep the coils energised. The CLI
// steers on an image sequence through the amplifier emulator on a real pseudo-terminal; during
// the run a later image is replaced by a named pipe that nobody writes (what a USB camera that
// stops delivering looks like to the loop). The coils must be at zero on the wire soon after,
// the run must end on the fault "camera stalled" (exit status 3), and SIGTERM must end a run
// that is waiting for a frame.
//
// The figures these tests print are measured here, on this machine; the bounds are generous
// (a loaded 2-core machine), the targets are 1 s to zero and 3 s to exit (docs/architecture.md).

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <string>
#include <vector>

#include "microsteer/sim/SimulatedRig.h"
#include "support/ChildProcess.h"
#include "support/EmulatorOnPty.h"

namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;
using microsteer::testing::EmulatorOnPty;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

constexpr double kUmPerPx = 0.345;

// `count` images img_00000.png ... that are all the same simulated frame (symbolic links to
// one PNG: thousands of frames cost nothing to make), and where its robot is.
struct ImageSequence {
    fs::path folder;
    std::string spec;       // images:<folder>/img_%05d.png
    std::string select_px;  // "x,y" of the robot
    std::string target_um;  // 14 um to its right, in image axes

    ImageSequence(const std::string& name, int count) {
        folder =
            fs::temp_directory_path() / ("microsteer_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(folder);
        fs::create_directories(folder);
        microsteer::sim::SimulationSettings s;
        s.width_px = 640;
        s.height_px = 512;
        s.um_per_px = kUmPerPx;
        s.distractor_count = 0;
        s.seed = 4;
        microsteer::sim::SimulatedRig rig = microsteer::sim::makeSimulatedRig(s);
        const auto frame = rig.camera->grab(1000ms).value();
        cv::imwrite((folder / "frame.png").string(), frame->image);
        const microsteer::PixelVec robot =
            s.imageToLab().toPixels(frame->ground_truth->particles.front().position_um);
        select_px = std::to_string(robot.x) + "," + std::to_string(robot.y);
        target_um =
            std::to_string((robot.x + 40.0) * kUmPerPx) + "," + std::to_string(robot.y * kUmPerPx);
        for (int i = 0; i < count; ++i)
            fs::create_symlink("frame.png", image(i));
        spec = "images:" + (folder / "img_%05d.png").string();
    }
    ~ImageSequence() {
        std::error_code ec;
        fs::remove_all(folder, ec);
    }

    fs::path image(int index) const {
        std::array<char, 32> name{};
        std::snprintf(name.data(), name.size(), "img_%05d.png", index);
        return folder / name.data();
    }

    // Replaces image `index` by a named pipe nobody writes, atomically (rename), so the loop
    // sees either the image or the pipe, never a missing file.
    void replaceByFifo(int index) const {
        const fs::path fifo = folder / "fifo.tmp";
        ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
        fs::rename(fifo, image(index));
    }
};

// Someone opening a file, seen through inotify: when the loop starts reading the image that
// will never come, i.e. right after it took the last frame.
class OpenWatch {
  public:
    explicit OpenWatch(const fs::path& path) : fd_(::inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {
        if (fd_ >= 0)
            ::inotify_add_watch(fd_, path.c_str(), IN_OPEN);
    }
    ~OpenWatch() {
        if (fd_ >= 0)
            ::close(fd_);
    }
    OpenWatch(const OpenWatch&) = delete;
    OpenWatch& operator=(const OpenWatch&) = delete;

    std::optional<Clock::time_point> wait(std::chrono::milliseconds timeout) const {
        pollfd p{fd_, POLLIN, 0};
        if (fd_ < 0 || ::poll(&p, 1, static_cast<int>(timeout.count())) <= 0)
            return std::nullopt;
        return Clock::now();
    }

  private:
    int fd_;
};

std::string joined(const ChildProcess& p) {
    std::string out;
    for (const std::string& line : p.lines())
        out += line + "\n";
    return out;
}

double ms(Clock::duration d) {
    return std::chrono::duration<double, std::milli>(d).count();
}

// When the loop started reading the pipe, i.e. right after it took its last frame. A reader
// that blocks in open() (as the loop did before issue 18 was fixed) is never reported: then
// the time of the replacement stands in, once the loop has had ample time to get there.
Clock::time_point loopAtThePipe(const OpenWatch& watch, Clock::time_point replaced_at) {
    return watch.wait(30s).value_or(replaced_at);
}

// Steers on the sequence through the emulator, stalls it at image `fifo_at`, and checks that
// the coils go to zero and the run ends on the fault.
void stallWhileArmed(const ImageSequence& images, int fifo_at, std::vector<std::string> extra) {
    EmulatorOnPty emu;
    std::vector<std::string> args{"run",
                                  "--source",
                                  images.spec,
                                  "--fps",
                                  "30",
                                  "--um-per-px",
                                  "0.345",
                                  "--coils",
                                  emu.coilSpec(),
                                  "--select",
                                  images.select_px,
                                  "--target",
                                  images.target_um,
                                  "--arm",
                                  "--frames",
                                  "100000"};
    args.insert(args.end(), extra.begin(), extra.end());
    ChildProcess cli(MICROSTEER_CLI_PATH, args, ChildProcess::Stderr::IntoLines);
    ASSERT_TRUE(emu.process().waitForLine("energised", 30s)) << "the coils were never energised:\n"
                                                             << joined(cli);

    const std::size_t energised_line = emu.process().lineCount();

    images.replaceByFifo(fifo_at);
    const Clock::time_point replaced_at = Clock::now();
    const OpenWatch watch(images.image(fifo_at));
    const Clock::time_point stalled_at = loopAtThePipe(watch, replaced_at);

    const auto zero = emu.process().waitForLine("every coil at zero", 10s, energised_line);
    const Clock::time_point zero_at = Clock::now();
    ASSERT_TRUE(zero) << "the coils stayed energised after the camera stalled:\n"
                      << joined(cli) << emu.allLines();
    std::printf("[ figure ] coils at zero %.0f ms after the last frame\n",
                ms(zero_at - stalled_at));

    const std::optional<int> status = cli.wait(10s);
    ASSERT_TRUE(status) << "the run did not end on the stall:\n" << joined(cli);
    std::printf("[ figure ] the CLI exited %.0f ms after the last frame\n",
                ms(Clock::now() - stalled_at));
    const std::string output = joined(cli);
    ASSERT_TRUE(WIFEXITED(*status)) << output;
    EXPECT_EQ(WEXITSTATUS(*status), 3) << output;
    EXPECT_NE(output.find("microsteer-cli run: fault at "), std::string::npos) << output;
    EXPECT_NE(output.find("camera stalled"), std::string::npos) << output;
    EXPECT_NE(output.find("field: off (camera stalled)"), std::string::npos) << output;
}

TEST(CliStall, ALockstepRunOnImagesZeroesTheCoilsWhenAnImageNeverArrives) {
    // Lockstep reads the symbolic links as fast as it can: the pipe goes far enough ahead
    // that the test replaces the image before the loop gets there.
    const ImageSequence images("stall_lockstep", 4000);
    stallWhileArmed(images, 2500, {});
}

TEST(CliStall, ARealtimeRunOnImagesZeroesTheCoilsWhenAnImageNeverArrives) {
    // Played at 30 fps: image 90 is due 3 s after the first.
    const ImageSequence images("stall_realtime", 200);
    stallWhileArmed(images, 90, {"--realtime"});
}

TEST(CliStall, SigtermEndsALockstepRunThatWaitsForAFrame) {
    // The simulated coils (no watchdog: the simulated world only moves with frames), so the
    // run waits for the image; on main it waited in imread() with SIGTERM blocked, forever.
    const ImageSequence images("stall_sigterm", 4000);
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--source", images.spec, "--fps", "30", "--um-per-px", "0.345",
                      "--frames", "100000"},
                     ChildProcess::Stderr::IntoLines);
    // The CLI's stdout is a pipe, so buffered until exit: the first image being read says
    // that the run has started.
    ASSERT_TRUE(OpenWatch(images.folder / "frame.png").wait(30s)) << joined(cli);
    images.replaceByFifo(2500);
    const Clock::time_point replaced_at = Clock::now();
    const OpenWatch watch(images.image(2500));
    loopAtThePipe(watch, replaced_at);
    const Clock::time_point signalled_at = Clock::now();
    cli.signal(SIGTERM);
    const std::optional<int> status = cli.wait(10s);
    ASSERT_TRUE(status) << "SIGTERM did not end the run:\n" << joined(cli);
    std::printf("[ figure ] exit %.0f ms after SIGTERM\n", ms(Clock::now() - signalled_at));
    const std::string output = joined(cli);
    ASSERT_TRUE(WIFEXITED(*status)) << output;
    EXPECT_EQ(WEXITSTATUS(*status), 0) << output;
    EXPECT_NE(output.find("ended: terminated (SIGTERM)"), std::string::npos) << output;
}

// Issue 18.6: one corrupt image in a sequence is skipped in lockstep as in real time (docs:
// skip it), counted with the dropped frames and named on stderr; before, lockstep ended the
// run there with "source failed" and status 1.
TEST(CliUnreadableImage, ALockstepRunSkipsACorruptImageAndCountsIt) {
    const ImageSequence images("corrupt_lockstep", 30);
    fs::remove(images.image(10));
    {
        std::FILE* f = std::fopen(images.image(10).c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fputs("\x89PNG but not really", f);
        std::fclose(f);
    }
    ChildProcess cli(
        MICROSTEER_CLI_PATH,
        {"run", "--source", images.spec, "--fps", "30", "--um-per-px", "0.345", "--frames", "100"},
        ChildProcess::Stderr::IntoLines);
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the run did not end:\n" << joined(cli);
    const std::string output = joined(cli);
    ASSERT_TRUE(WIFEXITED(*status)) << output;
    EXPECT_EQ(WEXITSTATUS(*status), 0) << output;
    EXPECT_NE(output.find("frames: 29\n"), std::string::npos) << output;
    EXPECT_NE(output.find("dropped frames: 1\n"), std::string::npos) << output;
    EXPECT_NE(output.find("skipped 1 unreadable image(s)"), std::string::npos) << output;
    EXPECT_NE(output.find("img_00010.png"), std::string::npos) << output;
    EXPECT_NE(output.find("ended: end of the source"), std::string::npos) << output;
}

}  // namespace
