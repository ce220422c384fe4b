// The coil command is zero unless everything is right: armed, a robot tracked, a goal; and an
// emergency stop, a coil fault, a lost robot, a stalled camera or a failure on the loop thread
// turn it off at once.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/LoopCore.h"
#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::pipeline {
namespace {

// A coil driver that records what it is told.
class RecordingCoils final : public coils::CoilDriver {
  public:
    void requestArm() override {
        if (refuse_arm) {
            progress = coils::ArmProgress::failed(makeError(ErrorCategory::Fatal, "refused"));
            return;
        }
        if (answer_later) {
            progress = coils::ArmProgress::pending();
            return;
        }
        armed = true;
        ++arms;
        progress = coils::ArmProgress::armed();
    }
    coils::ArmProgress armProgress() const override { return progress; }
    // The amplifier's answer to a pending request, when the test says it came.
    void confirmArm() {
        armed = true;
        ++arms;
        progress = coils::ArmProgress::armed();
    }
    Result<void> apply(const CoilCurrents_A& c) override {
        if (!armed)
            return makeError(ErrorCategory::InvalidArgument, "not armed");
        if (fail_apply)
            return makeError(ErrorCategory::Disconnected, "cable pulled");
        applied.push_back(c);
        return {};
    }
    void safeStop() noexcept override {
        armed = false;
        ++safe_stops;
        progress = {};  // a pending request is cancelled
    }
    coils::CoilStatus status() const override {
        coils::CoilStatus s;
        s.connected = true;
        s.armed = armed;
        s.fault_flags = fault_flags;
        s.message = fault_flags ? "overcurrent on coil 3" : "";
        return s;
    }
    std::string describe() const override { return "recording coils"; }

    bool armed{false};
    bool refuse_arm{false};
    bool answer_later{false};  // requestArm() stays pending until confirmArm()
    coils::ArmProgress progress;
    bool fail_apply{false};
    std::uint32_t fault_flags{0};
    int arms{0};
    int safe_stops{0};
    std::vector<CoilCurrents_A> applied;
};

double magnitude(const CoilCurrents_A& c) {
    double sum = 0.0;
    for (double v : c)
        sum += v * v;
    return std::sqrt(sum);
}

class LoopCoreSafety : public ::testing::Test {
  protected:
    LoopCoreSafety() {
        settings.simulation.seed = 5;
        settings.simulation.distractor_count = 0;
        settings.simulation.offset_deg = 40.0;
        rig = sim::makeSimulatedRig(settings.simulation);
        image_to_lab = settings.simulation.imageToLab();
        // Recording coils stand for real ones: the frame watchdog is on, at the simulator's
        // 30 fps (deadline max(5 x 33 ms, 200 ms) = 200 ms).
        core.emplace(coils, makeFieldCommander(settings.coils).value(), image_to_lab, settings,
                     FrameWatchdog::forSource(settings.simulation.fps));
    }

    camera::FramePtr nextFrame() {
        return rig.camera->grab(std::chrono::milliseconds(1000)).value();
    }

    // One loop iteration, with optional commands first.
    const TelemetrySample& step(const camera::FramePtr& frame,
                                std::vector<LoopCommand> commands = {}) {
        for (const LoopCommand& c : commands)
            core->handle(c, *frame);
        const TelemetrySample& t = core->steer(*frame, SteadyClock::now());
        core->observe(*frame);
        return t;
    }

    PixelVec robotPixel(const camera::Frame& f) const {
        return image_to_lab.toPixels(f.ground_truth->particles.front().position_um);
    }

    // Selects the robot, gives it a target 50 um away and arms.
    void selectTargetAndArm() {
        const camera::FramePtr f = nextFrame();
        const LabVec_um target =
            f->ground_truth->particles.front().position_um + LabVec_um{50.0, 0.0};
        step(f, {SelectRobotAt{robotPixel(*f), 20.0}, SetTarget{target}, Arm{}});
    }

    PipelineSettings settings;
    sim::SimulatedRig rig;
    ImageToLab image_to_lab{1.0, 1};
    RecordingCoils coils;
    std::optional<LoopCore> core;
};

TEST_F(LoopCoreSafety, NothingIsSentUntilArmed) {
    const camera::FramePtr f = nextFrame();
    const LabVec_um target = f->ground_truth->particles.front().position_um + LabVec_um{50.0, 0.0};
    step(f, {SelectRobotAt{robotPixel(*f), 20.0}, SetTarget{target}});
    // A click on the session's first frame takes effect after that frame's command (below).
    const TelemetrySample& t = step(nextFrame());
    EXPECT_EQ(t.track_state, RobotTrackState::Tracking);
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::NotArmed);
    for (int i = 0; i < 20; ++i)
        step(nextFrame());
    EXPECT_TRUE(coils.applied.empty());
}

// Selecting runs no full-frame detection on the critical path (issue 14): before the first
// detection pass the click waits for that frame's observe(), after its coil command; later it
// picks from the last pass's tracks. Shown with a frame the robot is not on: a detection of
// that frame would find nothing to select.
TEST_F(LoopCoreSafety, ASelectionComesFromTheLastDetectionPassNotFromANewDetection) {
    const camera::FramePtr first = nextFrame();
    const TelemetrySample& on_first = step(first, {SelectRobotAt{robotPixel(*first), 20.0}});
    EXPECT_EQ(on_first.track_state, RobotTrackState::NoSelection);        // not yet: no pass so far
    EXPECT_EQ(step(nextFrame()).track_state, RobotTrackState::Tracking);  // the first's pass

    step(nextFrame(), {ClearSelection{}});
    const camera::FramePtr seen = nextFrame();
    step(seen);
    auto empty = std::make_shared<camera::Frame>(*seen);
    empty->image = cv::Mat(seen->image.size(), seen->image.type(), cv::mean(seen->image));
    empty->sequence = seen->sequence + 1;
    empty->source_time_s = seen->source_time_s + 1.0 / 30.0;
    const TelemetrySample& t = step(empty, {SelectRobotAt{robotPixel(*seen), 20.0}});
    // Selected from the tracks; this frame shows no robot, so the tracker coasts.
    EXPECT_EQ(t.track_state, RobotTrackState::Coasting);
}

TEST_F(LoopCoreSafety, AGoalOutsideTheViewIsRefusedNamingThePointAndTheFieldStaysOff) {
    selectTargetAndArm();
    for (int i = 0; i < 10; ++i)
        step(nextFrame());
    ASSERT_TRUE(core->telemetry().field_on);
    // Once std::bad_alloc on the loop thread: 10^11 nodes to resample.
    const camera::FramePtr f = nextFrame();
    const TelemetrySample& t =
        step(f, {SetPath{{LabVec_um{100.0, 100.0}, LabVec_um{1e12, 100.0}}}});
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::NoGoal);
    EXPECT_NE(core->message().find("path point 2 of 2 at (1e+12, 100) um is outside"),
              std::string::npos)
        << core->message();
    step(nextFrame(), {SetTarget{LabVec_um{-5e9, 10.0}}});
    EXPECT_NE(core->message().find("target at (-5e+09, 10) um is outside"), std::string::npos)
        << core->message();
    EXPECT_FALSE(core->telemetry().field_on);
}

TEST_F(LoopCoreSafety, ArmedWithARobotAndATargetTheFieldIsOnAndWithinLimits) {
    selectTargetAndArm();
    for (int i = 0; i < 30; ++i)
        step(nextFrame());
    const TelemetrySample& t = core->telemetry();
    EXPECT_TRUE(t.field_on) << toString(t.field_off_reason);
    ASSERT_FALSE(coils.applied.empty());
    EXPECT_GT(magnitude(coils.applied.back()), 0.1);
    for (const CoilCurrents_A& c : coils.applied)
        for (std::size_t k = 0; k < c.size(); ++k)
            EXPECT_LE(std::abs(c[k]), settings.coils.limits.max_abs_A[k] + 1e-12);
}

TEST_F(LoopCoreSafety, EmergencyStopZeroesAtOnceAndStaysOffUntilArmedAgain) {
    selectTargetAndArm();
    for (int i = 0; i < 10; ++i)
        step(nextFrame());
    const int stops_before = coils.safe_stops;
    core->emergencyStop();
    EXPECT_GT(coils.safe_stops, stops_before);
    EXPECT_FALSE(coils.armed);
    const std::size_t applied_before = coils.applied.size();
    for (int i = 0; i < 10; ++i) {
        const TelemetrySample& t = step(nextFrame());
        EXPECT_FALSE(t.field_on);
        EXPECT_EQ(t.field_off_reason, FieldOffReason::EmergencyStop);
        EXPECT_EQ(magnitude(t.currents_commanded_A), 0.0);
    }
    EXPECT_EQ(coils.applied.size(), applied_before);  // nothing sent while disarmed
    step(nextFrame(), {Arm{}});
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    EXPECT_TRUE(core->telemetry().field_on);
}

TEST_F(LoopCoreSafety, ACoilFaultStopsTheCoilsAndNeedsAnExplicitArm) {
    selectTargetAndArm();
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    coils.fault_flags = static_cast<std::uint32_t>(coils::CoilFault::Overcurrent);
    const TelemetrySample& t = step(nextFrame());
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::CoilFault);
    EXPECT_FALSE(coils.armed);
    EXPECT_NE(core->message().find("overcurrent"), std::string::npos);
    coils.fault_flags = 0;
    for (int i = 0; i < 5; ++i)
        EXPECT_FALSE(step(nextFrame()).field_on);  // no silent re-arm
}

TEST_F(LoopCoreSafety, AFailedCommandSafeStops) {
    selectTargetAndArm();
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    coils.fail_apply = true;
    const int stops_before = coils.safe_stops;
    const TelemetrySample& t = step(nextFrame());
    EXPECT_GT(coils.safe_stops, stops_before);
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::CoilFault);
}

TEST_F(LoopCoreSafety, ALostRobotTurnsTheFieldOffAndSaysWhy) {
    selectTargetAndArm();
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    ASSERT_TRUE(core->telemetry().field_on);
    // The robot vanishes: frames of empty background from now on.
    camera::FramePtr f = nextFrame();
    auto blank = std::make_shared<camera::Frame>(*f);
    blank->image = cv::Mat(f->image.size(), f->image.type(), cv::Scalar(160));
    const int frames_to_lose =
        static_cast<int>(std::ceil(settings.tracking.max_coast_s * settings.simulation.fps)) + 3;
    for (int i = 0; i < frames_to_lose; ++i) {
        blank->sequence = f->sequence + 1 + static_cast<std::uint64_t>(i);
        blank->source_time_s = f->source_time_s + (i + 1) / settings.simulation.fps;
        step(blank);
    }
    const TelemetrySample& t = core->telemetry();
    EXPECT_EQ(t.track_state, RobotTrackState::Lost);
    EXPECT_FALSE(t.field_on);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::TrackLost);
    EXPECT_EQ(magnitude(coils.applied.back()), 0.0);
    EXPECT_NE(core->message().find("lost"), std::string::npos);
}

TEST_F(LoopCoreSafety, ACoilFaultIsLatchedWithItsFlagsInHex) {
    selectTargetAndArm();
    step(nextFrame());
    coils.fault_flags = static_cast<std::uint32_t>(coils::CoilFault::LinkLost);  // 0x10
    step(nextFrame());
    ASSERT_TRUE(core->fault());
    EXPECT_EQ(core->fault()->reason, FieldOffReason::CoilFault);
    EXPECT_EQ(core->fault()->coil_fault_flags, 0x10u);
    EXPECT_NE(core->fault()->message.find("flags 0x10 (link lost)"), std::string::npos)
        << core->fault()->message;
    coils.fault_flags = 0;
    step(nextFrame(), {Arm{}});
    EXPECT_FALSE(core->fault()) << "an explicit Arm acknowledges the fault";
}

// The stall of issue 18: the loop waits for a frame that never comes. Times are given, not
// measured, so this runs the same on any machine.
TEST_F(LoopCoreSafety, NoFrameForTheWatchdogDeadlineStopsTheCoilsUntilArmedAgain) {
    selectTargetAndArm();
    const SteadyTime t0 = SteadyClock::now();
    for (int i = 0; i < 5; ++i)
        core->steer(*nextFrame(), t0);
    ASSERT_TRUE(core->telemetry().field_on);
    ASSERT_EQ(core->frameWatchdog().deadline(), std::chrono::milliseconds(200));
    const CoilCurrents_A last = coils.applied.back();

    // Within the deadline the last command holds and is sent again: the loop is alive.
    const std::size_t applied_before = coils.applied.size();
    EXPECT_FALSE(core->waitingForFrame(t0 + std::chrono::milliseconds(150)));
    EXPECT_TRUE(coils.armed);
    ASSERT_EQ(coils.applied.size(), applied_before + 1);
    EXPECT_EQ(coils.applied.back(), last);

    // Past it: zeros, disarmed, and the fault says so, once.
    const int stops_before = coils.safe_stops;
    EXPECT_TRUE(core->waitingForFrame(t0 + std::chrono::milliseconds(250)));
    EXPECT_GT(coils.safe_stops, stops_before);
    EXPECT_FALSE(coils.armed);
    ASSERT_TRUE(core->fault());
    EXPECT_EQ(core->fault()->reason, FieldOffReason::CameraStalled);
    EXPECT_NE(core->message().find("camera stalled"), std::string::npos) << core->message();
    EXPECT_EQ(core->telemetry().field_off_reason, FieldOffReason::CameraStalled);
    EXPECT_EQ(magnitude(core->telemetry().currents_commanded_A), 0.0);
    EXPECT_FALSE(core->waitingForFrame(t0 + std::chrono::milliseconds(300)));

    // Frames come back: the field stays off until an explicit Arm.
    for (int i = 0; i < 3; ++i) {
        const TelemetrySample& t = step(nextFrame());
        EXPECT_FALSE(t.field_on);
        EXPECT_EQ(t.field_off_reason, FieldOffReason::CameraStalled);
    }
    step(nextFrame(), {Arm{}});
    for (int i = 0; i < 3; ++i)
        step(nextFrame());
    EXPECT_TRUE(core->telemetry().field_on);
    EXPECT_FALSE(core->fault());
}

TEST_F(LoopCoreSafety, AFailureOnTheLoopThreadZeroesTheCoilsAndIsLatched) {
    selectTargetAndArm();
    step(nextFrame());
    const int stops_before = coils.safe_stops;
    core->loopFailed("std::bad_alloc");
    EXPECT_GT(coils.safe_stops, stops_before);
    EXPECT_FALSE(coils.armed);
    ASSERT_TRUE(core->fault());
    EXPECT_EQ(core->fault()->reason, FieldOffReason::LoopFailed);
    EXPECT_NE(core->fault()->message.find("bad_alloc"), std::string::npos);
}

// Arming is a request whose answer the loop observes (issue 14.5): until the coils confirm,
// frames go on being tracked and controlled with the field off, and nothing is applied.
TEST_F(LoopCoreSafety, UntilTheCoilsConfirmArmingFramesGoOnWithTheFieldOff) {
    coils.answer_later = true;
    selectTargetAndArm();
    EXPECT_TRUE(core->arming());
    EXPECT_NE(core->message().find("arming: waiting for the coils to confirm"), std::string::npos)
        << core->message();
    for (int i = 0; i < 10; ++i) {
        const TelemetrySample& t = step(nextFrame());
        EXPECT_EQ(t.field_off_reason, FieldOffReason::Arming);
        EXPECT_FALSE(t.field_on);
        EXPECT_FALSE(t.armed);
        EXPECT_EQ(t.track_state, RobotTrackState::Tracking);
    }
    EXPECT_TRUE(coils.applied.empty());
    coils.confirmArm();
    for (int i = 0; i < 10; ++i)
        step(nextFrame());
    EXPECT_FALSE(core->arming());
    EXPECT_TRUE(core->armed());
    EXPECT_TRUE(core->telemetry().field_on) << toString(core->telemetry().field_off_reason);
    EXPECT_EQ(core->message(), "");
    EXPECT_GT(magnitude(coils.applied.back()), 0.1);
}

TEST_F(LoopCoreSafety, ADisarmAnEmergencyStopOrAStallWhileArmingCancelsTheRequest) {
    coils.answer_later = true;
    selectTargetAndArm();
    step(nextFrame(), {Disarm{}});
    EXPECT_FALSE(core->arming());
    EXPECT_EQ(coils.progress.state, coils::ArmState::None);  // the stop cancelled it
    coils.confirmArm();  // an answer after the stop arms nothing: the loop no longer asks
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(step(nextFrame()).field_off_reason, FieldOffReason::NotArmed);
    EXPECT_FALSE(core->armed());
    EXPECT_TRUE(coils.applied.empty());

    coils.safeStop();
    step(nextFrame(), {Arm{}});
    ASSERT_TRUE(core->arming());
    core->emergencyStop();
    EXPECT_FALSE(core->arming());
    EXPECT_EQ(step(nextFrame()).field_off_reason, FieldOffReason::EmergencyStop);

    step(nextFrame(), {Arm{}});
    ASSERT_TRUE(core->arming());
    const int stops = coils.safe_stops;
    EXPECT_TRUE(core->waitingForFrame(SteadyClock::now() + std::chrono::seconds(1)));
    EXPECT_GT(coils.safe_stops, stops);
    EXPECT_FALSE(core->arming());
    ASSERT_TRUE(core->fault());
    EXPECT_EQ(core->fault()->reason, FieldOffReason::CameraStalled);
    EXPECT_TRUE(coils.applied.empty());
}

TEST_F(LoopCoreSafety, ArmingThatFailsLaterIsReportedAsARefusedArm) {
    coils.answer_later = true;
    selectTargetAndArm();
    step(nextFrame());
    coils.progress = coils::ArmProgress::failed(
        makeError(ErrorCategory::Timeout, "the amplifier did not acknowledge ARM within 3000 ms"));
    const TelemetrySample& t = step(nextFrame());
    EXPECT_FALSE(core->arming());
    EXPECT_FALSE(t.armed);
    EXPECT_EQ(t.field_off_reason, FieldOffReason::NotArmed);
    EXPECT_EQ(core->message(),
              "cannot arm the coils: the amplifier did not acknowledge ARM within 3000 ms");
    EXPECT_TRUE(coils.applied.empty());
}

TEST(FrameWatchdog, AllowsFiveFrameIntervalsButNeverLessThan200ms) {
    using std::chrono::milliseconds;
    EXPECT_EQ(FrameWatchdog::forSource(30.0).deadline(), milliseconds(200));
    EXPECT_EQ(FrameWatchdog::forSource(100.0).deadline(), milliseconds(200));
    EXPECT_EQ(FrameWatchdog::forSource(10.0).deadline(), milliseconds(500));
    EXPECT_EQ(FrameWatchdog::forSource(2.0).deadline(), milliseconds(2500));
    EXPECT_FALSE(FrameWatchdog::disabled().overdue(SteadyClock::now() + std::chrono::hours(1)));
}

TEST(FrameWatchdog, ASourceWithoutANominalRateGetsFiveOfItsLongestRecentIntervals) {
    using std::chrono::milliseconds;
    FrameWatchdog w = FrameWatchdog::forSource(std::nullopt);
    const SteadyTime t0 = SteadyClock::now();
    w.frameArrived(t0);
    EXPECT_EQ(w.deadline(), milliseconds(200));
    w.frameArrived(t0 + milliseconds(300));
    w.frameArrived(t0 + milliseconds(500));
    EXPECT_EQ(w.deadline(), milliseconds(1500));
    EXPECT_FALSE(w.overdue(t0 + milliseconds(1900)));
    EXPECT_TRUE(w.overdue(t0 + milliseconds(2100)));
}

}  // namespace
}  // namespace microsteer::pipeline

namespace microsteer::pipeline {
namespace {

std::string eventsText(const DeviceEventLog& log) {
    std::string text;
    for (const DeviceEvent& e : log.readAfter(0, 1000)) {
        text += std::string(e.device.view()) + " | " + std::string(e.operation.view()) + " | " +
                std::string(toString(e.severity)) + " | " + std::string(e.text.view()) + "\n";
    }
    return text;
}

// Issue 14.6: the loop logs its transitions once each, under its devices' labels: the frame
// watchdog's stop, fault flags appearing and clearing (not once a frame), a refused arm.
TEST_F(LoopCoreSafety, TheEventLogGetsTheStallTheFaultFlagsAndARefusedArm) {
    const auto log = std::make_shared<DeviceEventLog>();
    core->setEvents(LoopEvents(log, "coils: test", "source: test"));
    selectTargetAndArm();
    const SteadyTime t0 = SteadyClock::now();
    for (int i = 0; i < 5; ++i)
        core->steer(*nextFrame(), t0);
    EXPECT_TRUE(core->waitingForFrame(t0 + std::chrono::milliseconds(250)));
    for (int i = 0; i < 3; ++i)
        step(nextFrame());
    coils.fault_flags = static_cast<std::uint32_t>(coils::CoilFault::Overcurrent);
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    coils.fault_flags = 0;
    for (int i = 0; i < 5; ++i)
        step(nextFrame());
    coils.refuse_arm = true;
    step(nextFrame(), {Arm{}});

    const std::string text = eventsText(*log);
    const auto at = [&](std::string_view needle) { return text.find(needle); };
    const std::size_t arm = at("coils: test | arm | info | armed\n");
    const std::size_t disarm =
        at("coils: test | disarm | warning | coils at zero and disarmed "
           "(camera stalled)\n");
    const std::size_t watchdog = at("source: test | frame watchdog | fault | camera stalled: ");
    const std::size_t latched = at("loop | fault latched | fault | camera stalled: ");
    const std::size_t fault =
        at("coils: test | fault | fault | flags 0x1 (overcurrent): "
           "overcurrent on coil 3\n");
    const std::size_t cleared =
        at("coils: test | fault cleared | info | fault flags cleared "
           "(were 0x1)\n");
    const std::size_t refused = at("coils: test | arm | fault | cannot arm the coils: refused\n");
    for (std::size_t p : {arm, disarm, watchdog, latched, fault, cleared, refused})
        ASSERT_NE(p, std::string::npos) << text;
    EXPECT_LT(arm, disarm) << text;
    EXPECT_LT(disarm, watchdog) << text;
    EXPECT_LT(watchdog, latched) << text;
    EXPECT_LT(latched, fault) << text;
    EXPECT_LT(fault, cleared) << text;
    EXPECT_LT(cleared, refused) << text;
    // Five frames with the flag set are one event, not five.
    EXPECT_EQ(text.find("coils: test | fault | fault |", fault + 1), std::string::npos) << text;
}

}  // namespace
}  // namespace microsteer::pipeline
