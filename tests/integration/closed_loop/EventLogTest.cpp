// The device event log end to end (issue 14.6): a loop on the simulated microscope and the
// amplifier emulator logs connect, arm, disarm and e-stop in order under its devices' labels;
// the threaded loop logs an e-stop from another thread; a fault the emulator injects reaches
// the log, the CLI's --verbose lines and the recording's events CSV; a limited amplifier
// shows up as a limit hit.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/LockstepRunner.h"
#include "support/ChildProcess.h"
#include "support/EmulatorOnPty.h"

namespace microsteer::pipeline {
namespace {

using namespace std::chrono_literals;
using microsteer::testing::ChildProcess;
using microsteer::testing::EmulatorOnPty;

using Step = std::pair<std::string, std::string>;  // device, operation

std::string describe(const std::vector<DeviceEvent>& events) {
    std::string text;
    for (const DeviceEvent& e : events)
        text += formatEventLine(e, SteadyTime{}) + "\n";
    return text;
}

// Whether `wanted` occurs in `events` in this order (other events may come between).
bool inOrder(const std::vector<DeviceEvent>& events, const std::vector<Step>& wanted) {
    std::size_t next = 0;
    for (const DeviceEvent& e : events) {
        if (next < wanted.size() && e.device.view() == wanted[next].first &&
            e.operation.view() == wanted[next].second)
            ++next;
    }
    return next == wanted.size();
}

const DeviceEvent* find(const std::vector<DeviceEvent>& events, std::string_view operation) {
    for (const DeviceEvent& e : events) {
        if (e.operation.view() == operation)
            return &e;
    }
    return nullptr;
}

TEST(EventLog, ALoopOnTheSimulatorAndTheEmulatorLogsItsDevicesInOrder) {
    EmulatorOnPty emu;
    PipelineSettings settings;
    settings.coils.spec = emu.coilSpec();
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    const std::shared_ptr<DeviceEventLog> log = devices->events;
    ASSERT_TRUE(log);
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    runner.post(SelectRobotAt{PixelVec{639.5, 511.5}});
    runner.post(SetTarget{LabVec_um{260.7, 335.6}});
    runner.post(Arm{});
    for (int i = 0; i < 10; ++i)
        ASSERT_TRUE(runner.step().ok());
    EXPECT_TRUE(runner.core().armed()) << runner.core().message();
    runner.post(Disarm{});
    for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(runner.step().ok());
    runner.post(Arm{});
    for (int i = 0; i < 3; ++i)
        ASSERT_TRUE(runner.step().ok());
    runner.emergencyStop();
    ASSERT_TRUE(runner.step().ok());
    runner.stopCoils();

    const std::vector<DeviceEvent> events = log->readAfter(0, 1000);
    const std::string coils = "coils: " + emu.coilSpec();
    EXPECT_TRUE(inOrder(events, {{"source: sim", "open"},
                                 {coils, "connect"},
                                 {"loop", "start"},
                                 {coils, "arm"},
                                 {coils, "disarm"},
                                 {coils, "arm"},
                                 {coils, "e-stop"},
                                 {"loop", "stop"}}))
        << describe(events);
    for (std::size_t i = 0; i < events.size(); ++i)
        EXPECT_EQ(events[i].sequence, i + 1) << describe(events);
    const DeviceEvent* connect = find(events, "connect");
    ASSERT_NE(connect, nullptr);
    EXPECT_NE(connect->text.view().find("amplifier"), std::string_view::npos)
        << connect->text.str();
    EXPECT_EQ(find(events, "fault"), nullptr) << describe(events);
}

TEST(EventLog, TheThreadedLoopLogsAnEmergencyStopFromAnotherThread) {
    PipelineSettings settings;
    settings.simulation.realtime = true;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;
    const std::shared_ptr<DeviceEventLog> log = devices->events;
    ClosedLoop loop(std::move(devices.value()), settings);
    EXPECT_EQ(loop.events(), log);
    ASSERT_TRUE(loop.post(SelectRobotAt{PixelVec{639.5, 511.5}}).ok());
    ASSERT_TRUE(loop.post(SetTarget{LabVec_um{260.7, 335.6}}).ok());
    ASSERT_TRUE(loop.post(Arm{}).ok());
    loop.start();
    const auto waitFor = [&](auto condition) {
        const SteadyTime give_up = SteadyClock::now() + 20s;
        while (SteadyClock::now() < give_up) {
            const auto s = loop.latestSnapshot();
            if (s && condition(*s))
                return true;
            std::this_thread::sleep_for(5ms);
        }
        return false;
    };
    ASSERT_TRUE(waitFor([](const LoopSnapshot& s) { return s.telemetry.armed; }));
    loop.emergencyStop();  // from this thread, as the window's button does
    ASSERT_TRUE(waitFor([](const LoopSnapshot& s) {
        return s.telemetry.field_off_reason == FieldOffReason::EmergencyStop;
    }));
    loop.stop();

    const std::vector<DeviceEvent> events = log->readAfter(0, 1000);
    EXPECT_TRUE(inOrder(events, {{"coils: sim", "connect"},
                                 {"loop", "start"},
                                 {"coils: sim", "arm"},
                                 {"coils: sim", "e-stop"},
                                 {"coils: sim", "e-stop"},
                                 {"loop", "stop"}}))
        << describe(events);
    const DeviceEvent* estop = find(events, "e-stop");
    ASSERT_NE(estop, nullptr);
    EXPECT_NE(estop->text.view().find("caller's thread"), std::string_view::npos)
        << describe(events);
    EXPECT_EQ(estop->severity, EventSeverity::Warning);
}

class Folder {
  public:
    Folder() {
        path_ = std::filesystem::temp_directory_path() /
                ("microsteer-event-log-" + std::to_string(std::random_device{}()));
        std::filesystem::create_directories(path_);
    }
    ~Folder() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
};

std::string eventsCsvIn(const std::filesystem::path& folder) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
        if (entry.path().string().ends_with("-events.csv")) {
            std::ifstream in(entry.path());
            std::stringstream text;
            text << in.rdbuf();
            return text.str();
        }
    }
    return {};
}

std::string allLines(const ChildProcess& p) {
    std::string text;
    for (const std::string& line : p.lines())
        text += line + "\n";
    return text;
}

TEST(EventLog, AnInjectedFaultReachesVerboseAndTheRecordingsEventsFile) {
    EmulatorOnPty emu({"--fault-clock", "arm", "--overcurrent-at", "1"});
    Folder folder;
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--frames", "1000000", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm", "--verbose",
                      "--log", folder.path().string()},
                     ChildProcess::Stderr::IntoLines);
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the run did not end on the fault";
    const std::string output = allLines(cli);
    ASSERT_TRUE(WIFEXITED(*status)) << output;
    EXPECT_EQ(WEXITSTATUS(*status), 3) << output;
    const std::string coils = "coils: " + emu.coilSpec();
    // --verbose: one line an event, as it happens, before the summary.
    const auto connect = cli.waitForLine("microsteer-cli run: event ", 1s);
    ASSERT_TRUE(connect) << output;
    EXPECT_NE(output.find("info    " + coils + "  connect: amplifier"), std::string::npos)
        << output;
    EXPECT_NE(output.find("info    " + coils + "  arm: armed"), std::string::npos) << output;
    const auto fault = cli.waitForLine("  fault latched: coil fault", 1s);
    ASSERT_TRUE(fault) << output;
    EXPECT_NE(fault->find("microsteer-cli run: event 20"), std::string::npos) << *fault;
    EXPECT_LT(output.find("fault latched"), output.find("frames: ")) << output;

    const std::string csv = eventsCsvIn(folder.path());
    ASSERT_FALSE(csv.empty()) << "no events CSV in the recording";
    EXPECT_EQ(csv.rfind("sequence,utc,steady_s,since_start_s,device,operation,severity,text,", 0),
              0u)
        << csv;
    EXPECT_NE(csv.find("," + coils + ",connect,info,"), std::string::npos) << csv;
    EXPECT_NE(csv.find("," + coils + ",arm,info,armed,"), std::string::npos) << csv;
    EXPECT_NE(csv.find(",loop,fault latched,fault,"), std::string::npos) << csv;
    // The flags the host saw first: 0x1 from a STATUS, 0x20 from the NACK, or both
    // (CliFaultExit); the latched fault names them either way.
    EXPECT_NE(csv.find("[flags 0x"), std::string::npos) << csv;
    EXPECT_NE(output.find(" events, "), std::string::npos) << output;
}

TEST(EventLog, AnAmplifierWithASmallerLimitShowsAsALimitHit) {
    EmulatorOnPty emu({"--max-current", "0.5"});
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"run", "--coils", emu.coilSpec(), "--frames", "120", "--seed", "8",
                      "--select", "639.5,511.5", "--target", "260.7,176.4", "--arm", "--verbose"},
                     ChildProcess::Stderr::IntoLines);
    const std::optional<int> status = cli.wait(60s);
    ASSERT_TRUE(status) << "the CLI did not finish";
    const std::string output = allLines(cli);
    EXPECT_EQ(*status, 0) << output;
    const auto limit = cli.waitForLine("  limit hit: current limit reached", 1s);
    ASSERT_TRUE(limit) << output;
    EXPECT_NE(limit->find("warning coils: " + emu.coilSpec()), std::string::npos) << *limit;
    // Without --verbose nothing of it is printed.
    ChildProcess quiet(MICROSTEER_CLI_PATH,
                       {"run", "--frames", "5", "--select", "639.5,511.5", "--arm"},
                       ChildProcess::Stderr::IntoLines);
    ASSERT_TRUE(quiet.wait(60s));
    EXPECT_EQ(allLines(quiet).find(" event "), std::string::npos) << allLines(quiet);
}

TEST(EventLog, TrialsVerbosePrintsEachTrialsEventsBeforeItsLine) {
    ChildProcess cli(MICROSTEER_CLI_PATH,
                     {"trials", "--trials", "1", "--distance-um", "30", "--verbose"},
                     ChildProcess::Stderr::IntoLines);
    const std::optional<int> status = cli.wait(120s);
    ASSERT_TRUE(status) << "the trials did not finish";
    const std::string output = allLines(cli);
    EXPECT_EQ(*status, 0) << output;
    const std::size_t arm = output.find("trial 0: event ");
    ASSERT_NE(arm, std::string::npos) << output;
    EXPECT_NE(output.find("info    coils: sim  arm: armed"), std::string::npos) << output;
    EXPECT_LT(output.find("info    coils: sim  arm: armed"), output.find("trial 0 (seed 1): "))
        << output;
}

}  // namespace
}  // namespace microsteer::pipeline
