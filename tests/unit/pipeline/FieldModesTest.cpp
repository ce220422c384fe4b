// The field modes of the loop: manual (limits still enforced), open-loop rolling (a rotating
// field, recorded in telemetry, covered by the frame watchdog), scripted (played in order,
// ended by its `end`, stopped by a disarm), and the script files.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/FieldModePlayer.h"
#include "microsteer/pipeline/FieldScript.h"
#include "microsteer/pipeline/LoopCore.h"
#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::pipeline {
namespace {

// A coil driver that records what it is told (the loop's view of real coils).
class RecordingCoils final : public coils::CoilDriver {
  public:
    void requestArm() override { armed = true; }
    coils::ArmProgress armProgress() const override {
        return armed ? coils::ArmProgress::armed() : coils::ArmProgress{};
    }
    Result<void> apply(const CoilCurrents_A& c) override {
        if (!armed)
            return makeError(ErrorCategory::InvalidArgument, "not armed");
        applied.push_back(c);
        return {};
    }
    void safeStop() noexcept override {
        armed = false;
        ++safe_stops;
    }
    coils::CoilStatus status() const override {
        coils::CoilStatus s;
        s.connected = true;
        s.armed = armed;
        return s;
    }
    std::string describe() const override { return "recording coils"; }

    bool armed{false};
    int safe_stops{0};
    std::vector<CoilCurrents_A> applied;
};

double magnitude(const CoilCurrents_A& c) {
    double sum = 0.0;
    for (double v : c)
        sum += v * v;
    return std::sqrt(sum);
}

double norm(const FieldVector_mT& b) {
    return std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
}

class FieldModes : public ::testing::Test {
  protected:
    FieldModes() {
        settings.simulation.seed = 3;
        settings.simulation.distractor_count = 0;
        rig = sim::makeSimulatedRig(settings.simulation);
        core.emplace(coils, makeFieldCommander(settings.coils).value(),
                     settings.simulation.imageToLab(), settings,
                     FrameWatchdog::forSource(settings.simulation.fps));
    }

    camera::FramePtr nextFrame() {
        return rig.camera->grab(std::chrono::milliseconds(1000)).value();
    }

    const TelemetrySample& step(std::vector<LoopCommand> commands = {}) {
        const camera::FramePtr frame = nextFrame();
        for (const LoopCommand& c : commands)
            core->handle(c, *frame);
        const TelemetrySample& t = core->steer(*frame, SteadyClock::now());
        core->observe(*frame);
        return t;
    }

    PipelineSettings settings;
    sim::SimulatedRig rig;
    RecordingCoils coils;
    std::optional<LoopCore> core;
};

TEST_F(FieldModes, ManualAppliesTheFieldItIsToldWithoutARobotAndWithinTheCoilLimits) {
    FieldModeSettings manual;
    manual.mode = FieldMode::Manual;
    manual.manual_direction_deg = 30.0;
    manual.manual_magnitude_mT = 1.0;
    step({SetFieldMode{manual}, Arm{}});
    for (int i = 0; i < 30; ++i)
        step();
    TelemetrySample t = core->telemetry();
    EXPECT_TRUE(t.field_on);
    EXPECT_EQ(t.field_mode, "manual");
    EXPECT_NEAR(std::atan2(t.field_commanded_mT.y, t.field_commanded_mT.x), degToRad(30.0), 1e-3);
    EXPECT_NEAR(norm(t.field_commanded_mT), 1.0, 1e-3);

    // 20 mT asked: the coils' 2 A limit scales it down, the direction is kept.
    manual.manual_direction_deg = -100.0;
    manual.manual_magnitude_mT = 20.0;
    step({SetFieldMode{manual}});
    for (int i = 0; i < 60; ++i)
        step();
    t = core->telemetry();
    for (double a : t.currents_commanded_A)
        EXPECT_LE(std::abs(a), settings.coils.limits.max_abs_A[0] + 1e-9);
    EXPECT_NEAR(std::atan2(t.field_commanded_mT.y, t.field_commanded_mT.x), degToRad(-100.0), 1e-3);
    EXPECT_LT(norm(t.field_commanded_mT), 3.0);
}

TEST_F(FieldModes, RollingRotatesTheFieldAndTelemetryNamesTheModeAlphaAndFrequency) {
    FieldModeSettings rolling;
    rolling.mode = FieldMode::Rolling;
    rolling.rolling_amplitude_mT = 1.0;
    rolling.rolling_frequency_Hz = 1.0;
    rolling.rolling_alpha_deg = 0.0;  // axis +x: the field turns in the y-z plane
    step({SetFieldMode{rolling}, Arm{}});
    double largest_z = 0.0;
    double smallest_z = 0.0;
    double largest_x = 0.0;
    for (int i = 0; i < 60; ++i) {
        const TelemetrySample& t = step();
        largest_z = std::max(largest_z, t.field_commanded_mT.z);
        smallest_z = std::min(smallest_z, t.field_commanded_mT.z);
        largest_x = std::max(largest_x, std::abs(t.field_commanded_mT.x));
    }
    EXPECT_GT(largest_z, 0.8);
    EXPECT_LT(smallest_z, -0.8);
    EXPECT_LT(largest_x, 1e-6);
    const TelemetrySample& t = core->telemetry();
    EXPECT_TRUE(t.field_on);
    EXPECT_EQ(t.field_mode, "rolling");
    EXPECT_EQ(t.phase, "rolling");
    EXPECT_NEAR(t.rolling_frequency_Hz, 1.0, 1e-12);
    EXPECT_NEAR(t.rolling_alpha_rad, 0.0, 1e-12);
}

TEST_F(FieldModes, TheFrameWatchdogZeroesARollingField) {
    FieldModeSettings rolling;
    rolling.mode = FieldMode::Rolling;
    step({SetFieldMode{rolling}, Arm{}});
    const SteadyTime t0 = SteadyClock::now();
    for (int i = 0; i < 20; ++i)
        core->steer(*nextFrame(), t0);
    ASSERT_TRUE(core->telemetry().field_on);
    ASSERT_GT(magnitude(coils.applied.back()), 0.1);
    EXPECT_FALSE(core->waitingForFrame(t0 + std::chrono::milliseconds(150)));
    EXPECT_TRUE(coils.armed);
    EXPECT_TRUE(core->waitingForFrame(t0 + std::chrono::milliseconds(1000)));
    EXPECT_FALSE(coils.armed);
    ASSERT_TRUE(core->fault());
    EXPECT_EQ(core->fault()->reason, FieldOffReason::CameraStalled);
    EXPECT_EQ(magnitude(core->telemetry().currents_commanded_A), 0.0);
    // Frames again: still off until an explicit Arm.
    const TelemetrySample& t = step();
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::CameraStalled);
}

std::shared_ptr<const FieldScript> script(const std::string& csv) {
    Result<FieldScript> s = parseFieldScriptCsv(csv, "test.csv");
    EXPECT_TRUE(s) << (s ? "" : s.error().message);
    return std::make_shared<const FieldScript>(s.value());
}

TEST_F(FieldModes, AScriptPlaysInOrderAndEndsWithTheFieldOff) {
    FieldModeSettings scripted;
    scripted.mode = FieldMode::Scripted;
    const auto actions = script(
        "t_s,action,a,b,c\n"
        "0,uniform,1,0,0\n"
        "0.5,uniform,0,-1,0\n"
        "1.0,rolling,1,1,0\n"
        "1.5,end\n");
    step({SetFieldMode{scripted, actions}, Arm{}});  // t = 0 of the script
    std::vector<TelemetrySample> rows;
    for (int i = 0; i < 60; ++i)
        rows.push_back(step());
    // 30 fps: frame 10 is 1/3 s into the script, frame 25 is 0.83 s, frame 40 is 1.33 s.
    EXPECT_NEAR(rows[9].field_commanded_mT.x, 1.0, 0.05);
    EXPECT_NEAR(rows[24].field_commanded_mT.y, -1.0, 0.05);
    EXPECT_EQ(rows[39].phase, "script: rolling");
    EXPECT_GT(std::abs(rows[39].field_commanded_mT.z), 0.0);
    EXPECT_FALSE(rows[59].field_on);
    EXPECT_EQ(rows[59].field_off_reason, FieldOffReason::ScriptEnded);
    EXPECT_EQ(magnitude(rows[59].currents_commanded_A), 0.0);
    EXPECT_TRUE(coils.armed);  // ended, not faulted
}

TEST_F(FieldModes, ADisarmStopsAScriptAndArmingPlaysItFromTheStart) {
    FieldModeSettings scripted;
    scripted.mode = FieldMode::Scripted;
    const auto actions = script("0,uniform,1,0,0\n1,uniform,0,1,0\n10,end\n");
    step({SetFieldMode{scripted, actions}, Arm{}});
    for (int i = 0; i < 40; ++i)
        step();
    ASSERT_NEAR(core->telemetry().field_commanded_mT.y, 1.0, 0.05);
    const TelemetrySample& off = step({Disarm{}});
    EXPECT_FALSE(off.field_on);
    EXPECT_FALSE(coils.armed);
    for (int i = 0; i < 5; ++i)
        step();
    step({Arm{}});
    const TelemetrySample& again = step();
    // The first action again (ramping up from zero at the coils' slew limit).
    EXPECT_GT(again.field_commanded_mT.x, 0.5);
    EXPECT_NEAR(again.field_commanded_mT.y, 0.0, 1e-9);
}

TEST(FieldScript, ReadsCsvWithAHeaderCommentsAndPaddedCells) {
    Result<FieldScript> s = parseFieldScriptCsv(
        "\xEF\xBB\xBFtime,action,p1,p2,p3\r\n# warm-up\n0,uniform,1,0,0,,\n"
        "2,rolling,2,1.5,90\n3,rolling,2,3,45,60,70\n4,off\n5,end\n",
        "lab.csv");
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s.value().actions.size(), 5u);
    EXPECT_EQ(s.value().actions[1].kind, FieldActionKind::Rolling);
    EXPECT_NEAR(s.value().actions[1].waveform.gamma_rad, kPi / 2, 1e-12);
    EXPECT_NEAR(s.value().actions[2].waveform.psi_rad, degToRad(70.0), 1e-12);
    EXPECT_EQ(s.value().actions[2].line, 5);
    EXPECT_EQ(s.value().duration_s(), 5.0);
}

TEST(FieldScript, NamesTheLineOfEveryMistake) {
    const auto error = [](const std::string& text) {
        Result<FieldScript> s = parseFieldScriptCsv(text, "lab.csv");
        return s ? std::string("accepted") : s.error().message;
    };
    EXPECT_NE(error("0,uniform,1,0\n1,end\n").find("lab.csv line 1: uniform takes"),
              std::string::npos);
    EXPECT_NE(error("0,spin,1\n1,end\n").find("unknown action 'spin'"), std::string::npos);
    EXPECT_NE(error("0,off\n0,end\n").find("line 2: times must increase"), std::string::npos);
    EXPECT_NE(error("0,uniform,1,0,0\n").find("the last action must be 'end'"), std::string::npos);
    EXPECT_NE(error("0,rolling,2,1,0,200\n1,end\n").find("gamma_deg"), std::string::npos);
    EXPECT_NE(error("0,uniform,x,0,0\n1,end\n").find("'x' is not a number"), std::string::npos);
    EXPECT_NE(error("").find("no actions"), std::string::npos);
}

TEST(FieldScript, ReadsTheSameActionsFromJson) {
    Result<FieldScript> s = parseFieldScriptJson(
        R"({"actions": [{"t_s": 0, "action": "uniform", "bx_mT": 1, "by_mT": 0, "bz_mT": 0},
                        {"t_s": 2, "action": "rolling", "amplitude_mT": 2, "frequency_Hz": 1.5,
                         "alpha_deg": 90}, {"t_s": 6, "action": "end"}]})",
        "lab.json");
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s.value().actions.size(), 3u);
    EXPECT_NEAR(s.value().actions[1].waveform.alpha_rad, kPi / 2, 1e-12);
    Result<FieldScript> bad = parseFieldScriptJson(
        R"({"actions": [{"t_s": 0, "action": "uniform", "bx": 1}]})", "lab.json");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message.find("lab.json action 1: unknown key \"bx\""), std::string::npos)
        << bad.error().message;
}

TEST(FieldModePlayer, ClosedLoopRollingRollsAlongTheControllersDirection) {
    FieldModeSettings s;
    s.mode = FieldMode::ClosedLoopRolling;
    FieldModePlayer player(s);
    // The controller wants to go along +y: alpha = 180 deg, the axis along -x.
    for (int i = 0; i < 100; ++i)
        player.rollAlong(FieldVector_mT{0.0, 1.0, 0.0}, i / 30.0);
    ASSERT_NE(player.rendered(), nullptr);
    EXPECT_NEAR(std::abs(wrapAngle_rad(player.rendered()->alpha_rad)), kPi, 1e-9);
    const FieldVector_mT heading = player.rollingHeadingVector(1.0);
    EXPECT_NEAR(heading.x, 0.0, 1e-9);
    EXPECT_NEAR(heading.y, 1.0, 1e-9);
    player.stopped();
    EXPECT_EQ(player.rendered(), nullptr);
}

}  // namespace
}  // namespace microsteer::pipeline
