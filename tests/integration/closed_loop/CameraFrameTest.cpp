// Issue 17's camera-to-coil frame, end to end on the simulated microscope: in a world whose
// camera is mirrored and turned by 70 deg, calibrate-frame recovers both and steering then
// succeeds as in the default world; without it the live handedness check stops the run with
// its message instead of letting the robot spiral. The large counts (no false stop in the
// default world) come from `microsteer-cli trials`, in docs/performance.md.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "microsteer/core/Angles.h"
#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LockstepRunner.h"
#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/pipeline/TrialHarness.h"

namespace microsteer::pipeline {
namespace {

double angleBetween_deg(double a_deg, double b_deg) {
    return radToDeg(wrapAngle_rad(degToRad(a_deg - b_deg)));
}

PipelineSettings mountedWorld(double offset_deg) {
    PipelineSettings s;
    s.simulation.camera_rotation_deg = 70.0;
    s.simulation.camera_mirror = true;
    s.simulation.offset_deg = offset_deg;  // the robot's own angle, known to the test
    s.simulation.seed = 5;
    return s;
}

// calibrate-frame through the loop, on the robot in the middle of the view.
FrameCalibrationStatus calibrate(const PipelineSettings& settings) {
    Result<Devices> devices = openDevices(settings);
    EXPECT_TRUE(devices.ok());
    LockstepRunner runner(std::move(devices.value()), settings);
    EXPECT_TRUE(runner.step().ok());
    runner.post(SelectRobotAt{PixelVec{639.5, 511.5}});
    runner.post(Arm{});
    runner.post(CalibrateFrame{FrameCalibrationSettings{}});
    for (int n = 0; n < 30 * 120; ++n) {
        EXPECT_TRUE(runner.step().ok());
        const auto& status = runner.core().frameCalibration();
        if (status && !status->running)
            return *status;
    }
    ADD_FAILURE() << "calibrate-frame did not finish in two minutes of simulated time";
    return {};
}

// With a robot whose moment is along its motion (offset 0) the fitted rotation is the
// camera's; with an offset the fit's rotation is the camera's plus the offset: motion alone
// cannot tell the two apart, and the sum is what makes a field heading move the robot that
// way in the image. The mirror is recovered either way.
TEST(CameraFrame, CalibrateFrameRecoversAMirroredCameraTurnedBy70Degrees) {
    for (const double offset : {0.0, 35.0, -120.0}) {
        const FrameCalibrationStatus status = calibrate(mountedWorld(offset));
        ASSERT_TRUE(status.fit) << status.failure;
        EXPECT_TRUE(status.fit->frame.mirrored()) << offset;
        EXPECT_NEAR(angleBetween_deg(status.fit->frame.rotation_deg(), 70.0 + offset), 0.0, 5.0)
            << "offset " << offset << ": found " << status.fit->frame.rotation_deg();
        EXPECT_TRUE(status.fit->confident) << status.fit->verdict;
        EXPECT_EQ(status.samples.size(), 8u);
        std::printf(
            "[figures] offset %.0f deg: rotation %.2f deg (expected %.0f), residual "
            "%.2f deg, other handedness %.1f deg\n",
            offset, status.fit->frame.rotation_deg(), 70.0 + offset, status.fit->residual_rms_deg,
            status.fit->other_residual_rms_deg);
    }
}

TEST(CameraFrame, WithoutARobotSelectedCalibrationIsRefused) {
    PipelineSettings settings = mountedWorld(0.0);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    runner.post(CalibrateFrame{FrameCalibrationSettings{}});
    ASSERT_TRUE(runner.step().ok());
    EXPECT_FALSE(runner.core().frameCalibration().has_value());
    EXPECT_NE(runner.core().message().find("select"), std::string::npos);
}

TrialConfig trials(bool mounted, bool calibrated) {
    TrialConfig config;
    config.seed = 300;
    config.hold_s = 3.0;
    config.camera_rotation_deg = mounted ? 70.0 : 0.0;
    config.camera_mirror = mounted;
    config.calibrate_frame = calibrated;
    return config;
}

TEST(CameraFrame, AfterCalibrationSteeringSucceedsAsInTheDefaultWorld) {
    std::vector<double> latencies;
    for (int i = 0; i < 3; ++i) {
        const TrialResult plain = runTrial(trials(false, false), i, latencies);
        const TrialResult calibrated = runTrial(trials(true, true), i, latencies);
        EXPECT_TRUE(plain.success) << plain.failure;
        EXPECT_TRUE(calibrated.success) << calibrated.failure;
        EXPECT_TRUE(calibrated.calibrated_mirror);
        EXPECT_LE(calibrated.time_ratio, 1.5) << "trial " << i;
        EXPECT_LE(calibrated.time_ratio, plain.time_ratio + 0.3) << "trial " << i;
    }
}

TEST(CameraFrame, WithoutCalibrationTheHandednessCheckStopsTheRun) {
    std::vector<double> latencies;
    for (int i = 0; i < 3; ++i) {
        const TrialResult r = runTrial(trials(true, false), i, latencies);
        EXPECT_FALSE(r.success);
        EXPECT_EQ(r.stopped_by, "wrong handedness") << r.failure;
        // Stopped before the robot could spiral out of view: well within half a minute.
        EXPECT_LT(r.frames, 30 * 30) << "trial " << i;
    }
}

TEST(CameraFrame, TheCheckNeverStopsARunInTheDefaultWorld) {
    std::vector<double> latencies;
    for (const TrialTask task : {TrialTask::Target, TrialTask::Path}) {
        for (const control::ControllerMode mode :
             {control::ControllerMode::Adaptive, control::ControllerMode::Paper}) {
            TrialConfig config = trials(false, false);
            config.task = task;
            config.mode = mode;
            for (int i = 0; i < 2; ++i) {
                const TrialResult r = runTrial(config, i, latencies);
                EXPECT_TRUE(r.stopped_by.empty()) << r.failure;
            }
        }
    }
}

// The stop's message names the remedy, and the loop's coils are at zero.
TEST(CameraFrame, TheStopSaysWhatToDoAndZeroesTheCoils) {
    PipelineSettings settings = mountedWorld(0.0);
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok());
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    runner.post(SelectRobotAt{PixelVec{639.5, 511.5}});
    runner.post(SetTarget{runner.devices().image_to_lab.toLab(PixelVec{300.0, 300.0})});
    runner.post(Arm{});
    for (int n = 0; n < 30 * 60 && !runner.core().fault(); ++n)
        ASSERT_TRUE(runner.step().ok());
    ASSERT_TRUE(runner.core().fault());
    EXPECT_EQ(runner.core().fault()->reason, FieldOffReason::WrongHandedness);
    EXPECT_NE(runner.core().fault()->message.find("calibrate-frame"), std::string::npos);
    ASSERT_TRUE(runner.step().ok());
    EXPECT_FALSE(runner.telemetry().armed);
    EXPECT_FALSE(runner.telemetry().field_on);
    for (const double i : runner.telemetry().currents_commanded_A)
        EXPECT_EQ(i, 0.0);
}

struct Cli {
    int status{-1};
    std::string output;
};

Cli runCli(const std::string& arguments) {
    const std::string command = std::string(MICROSTEER_CLI_PATH) + " " + arguments + " 2>&1";
    Cli o;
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

// The CLI: calibrate-frame writes the settings; `run` with them reaches the target that the
// same run without them is stopped short of (exit 3, the message naming calibrate-frame).
TEST(CameraFrame, TheCliCalibratesWritesTheSettingsAndRunThenReachesTheTarget) {
    const auto dir = std::filesystem::temp_directory_path() / "microsteer_calibrate_frame";
    std::filesystem::create_directories(dir);
    const auto config = dir / "mounted.json";
    const auto calibrated = dir / "calibrated.json";
    std::filesystem::remove(calibrated);
    {
        std::ofstream f(config);
        f << toJson(mountedWorld(20.0));
    }
    const Cli cal =
        runCli("calibrate-frame --config " + config.string() + " --out " + calibrated.string());
    ASSERT_EQ(cal.status, 0) << cal.output;
    EXPECT_NE(cal.output.find("mirrored"), std::string::npos) << cal.output;
    Result<PipelineSettings> written = settingsFromJsonFile(calibrated);
    ASSERT_TRUE(written.ok());
    EXPECT_TRUE(written->coils.camera_mirror);
    EXPECT_NEAR(angleBetween_deg(written->coils.camera_rotation_deg, 90.0), 0.0, 5.0);
    EXPECT_TRUE(written->simulation.camera_mirror);  // the rest of --config is kept

    const std::string steer = " --select 639.5,511.5 --target 300,176 --arm --duration 40";
    const Cli before = runCli("run --config " + config.string() + steer);
    EXPECT_EQ(before.status, 3) << before.output;
    EXPECT_NE(before.output.find("wrong handedness"), std::string::npos) << before.output;
    EXPECT_NE(before.output.find("calibrate-frame"), std::string::npos) << before.output;
    const Cli after = runCli("run --config " + calibrated.string() + steer);
    EXPECT_EQ(after.status, 0) << after.output;
    EXPECT_NE(after.output.find("field: on"), std::string::npos) << after.output;
    const std::size_t at = after.output.find(" um from the goal");
    ASSERT_NE(at, std::string::npos) << after.output;
    const std::size_t from = after.output.rfind(' ', at - 1);
    EXPECT_LT(std::stod(after.output.substr(from + 1, at - from - 1)), 10.0) << after.output;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace microsteer::pipeline
