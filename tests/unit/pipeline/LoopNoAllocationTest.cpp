// The whole loop allocates nothing per frame in steady state (issue 14): selecting, steering to
// a target, holding there, the detection passes and linking, and filling the snapshot the
// observers and the recorder get. A dedicated executable, because replacing operator new
// affects the whole program.

#include <gtest/gtest.h>

#include "support/CountingOperatorNew.h"

#include "CommandInbox.h"

#include <chrono>
#include <optional>

#include "microsteer/camera/LatestFrameSlot.h"
#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/LoopCore.h"
#include "microsteer/pipeline/LoopSnapshot.h"
#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::pipeline {
namespace {

struct FrameCounts {
    long allocations{0};
    int frames{0};
    int frames_field_on{0};
    int frames_held{0};
};

// Steers the simulated robot to a target 60 um away and holds it there, counting operator new
// inside the loop's own calls (the simulator's rendering is the camera's, not the loop's).
FrameCounts countDuringSession(PipelineSettings settings, int frames, int warm_up_frames) {
    settings.simulation.seed = 11;
    settings.simulation.distractor_count = 4;
    sim::SimulatedRig rig = sim::makeSimulatedRig(settings.simulation);
    const ImageToLab image_to_lab = settings.simulation.imageToLab();
    LoopCore core(*rig.coils, makeFieldCommander(settings.coils, *rig.coils).value(), image_to_lab,
                  settings, FrameWatchdog::disabled());
    LoopSnapshot snapshot;
    FrameCounts counts;
    for (int k = 0; k < frames; ++k) {
        const camera::FramePtr frame = rig.camera->grab(std::chrono::milliseconds(1000)).value();
        const long before = test::allocationsSoFar();
        if (k == 0) {
            const LabVec_um robot_um = frame->ground_truth->particles.front().position_um;
            core.handle(SelectRobotAt{image_to_lab.toPixels(robot_um), 20.0}, *frame);
            core.handle(SetTarget{robot_um + LabVec_um{60.0, 0.0}}, *frame);
            core.handle(Arm{}, *frame);
        }
        const TelemetrySample& t = core.steer(*frame, SteadyClock::now());
        core.observe(*frame);
        core.fillSnapshot(snapshot);
        snapshot.frame = frame;
        const long during = test::allocationsSoFar() - before;
        if (k < warm_up_frames)
            continue;
        counts.allocations += during;
        ++counts.frames;
        counts.frames_field_on += t.field_on ? 1 : 0;
        counts.frames_held += t.phase == std::string_view("holding") ? 1 : 0;
    }
    return counts;
}

TEST(LoopNoAllocation, SteeringToATargetAndHoldingAllocatesNothingPerFrame) {
    PipelineSettings settings;
    const FrameCounts c = countDuringSession(settings, 900, 60);
    EXPECT_EQ(c.allocations, 0) << "over " << c.frames << " frames";
    // The session really steered and held: the count covers both.
    EXPECT_GT(c.frames_field_on, 600);
    EXPECT_GT(c.frames_held, 100);
}

TEST(LoopNoAllocation, TheCounterSeesTheLoopsFirstFrames) {
    // The first frames fill every buffer: a counter that sees nothing there sees nothing.
    PipelineSettings settings;
    const FrameCounts c = countDuringSession(settings, 3, 0);
    EXPECT_GT(c.allocations, 0);
}

// The command path (issue 14.5): taking commands out of the inbox allocates nothing on the
// loop's side (the producer's push may), and neither does handling an Arm of coils that arm at
// once, a Disarm or a cleared goal.
TEST(LoopNoAllocation, TakingCommandsFromTheInboxAllocatesNothingOnTheLoopSide) {
    PipelineSettings settings;
    settings.simulation.seed = 11;
    sim::SimulatedRig rig = sim::makeSimulatedRig(settings.simulation);
    LoopCore core(*rig.coils, makeFieldCommander(settings.coils, *rig.coils).value(),
                  settings.simulation.imageToLab(), settings, FrameWatchdog::disabled());
    const camera::FramePtr frame = rig.camera->grab(std::chrono::milliseconds(1000)).value();
    core.handle(Arm{}, *frame);
    core.steer(*frame, SteadyClock::now());
    core.handle(Disarm{}, *frame);
    CommandInbox inbox;
    long allocations = 0;
    std::size_t taken = 0;
    for (int round = 0; round < 50; ++round) {
        for (const LoopCommand& c : {LoopCommand{Arm{}}, LoopCommand{ClearGoal{}},
                                     LoopCommand{Disarm{}}, LoopCommand{Arm{}}}) {
            ASSERT_TRUE(inbox.post(LoopCommand{c}).ok());
        }
        const long before = test::allocationsSoFar();
        taken += inbox.drain([&](const LoopCommand& c) { core.handle(c, *frame); });
        allocations += test::allocationsSoFar() - before;
    }
    EXPECT_EQ(taken, 200u);
    EXPECT_EQ(allocations, 0);
    EXPECT_TRUE(core.armed());  // the commands really ran: the last one armed
}

// The frame hand-over (issue 14.3): publishing into the loop's slot (a camera's thread, or the
// capture thread) and taking out of it (the loop thread) allocate nothing, replaced frames
// included; frames move as shared pointers.
TEST(LoopNoAllocation, HandingFramesOverThroughTheSlotAllocatesNothing) {
    camera::LatestFrameSlot slot;
    std::vector<camera::FramePtr> frames;
    for (int i = 0; i < 3; ++i)
        frames.push_back(std::make_shared<camera::Frame>());
    long allocations = 0;
    std::uint64_t taken = 0;
    for (int round = 0; round < 100; ++round) {
        const long before = test::allocationsSoFar();
        slot.publish(frames[0], SteadyClock::now());
        slot.publish(frames[1], SteadyClock::now());  // replaces the untaken one: a drop
        taken += slot.take(std::chrono::milliseconds(0)).frame ? 1 : 0;
        slot.publish(frames[2], SteadyClock::now());
        taken += slot.take(std::chrono::milliseconds(10)).frame ? 1 : 0;
        taken += slot.take(std::chrono::milliseconds(0)).frame ? 1 : 0;  // empty: times out
        allocations += test::allocationsSoFar() - before;
    }
    EXPECT_EQ(taken, 200u);
    EXPECT_EQ(slot.dropped(), 100u);
    EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace microsteer::pipeline
