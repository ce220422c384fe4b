// Where a push source's frames go: its own slot (its grab()) until a consumer attaches, then
// the consumer's slot, with what was pending moved over and nothing counted twice.

#include "PushFrameTarget.h"

#include <gtest/gtest.h>

namespace microsteer::camera {
namespace {

using std::chrono::milliseconds;

FramePtr frameWithSequence(std::uint64_t sequence) {
    auto f = std::make_shared<Frame>();
    f->sequence = sequence;
    return f;
}

TEST(PushFrameTarget, UntilAttachedFramesGoToTheSourcesOwnSlot) {
    PushFrameTarget target;
    target.publish(frameWithSequence(1), SteadyClock::now());
    target.publish(frameWithSequence(2), SteadyClock::now());
    const Result<FramePtr> grabbed = target.grab(milliseconds(0), "camera");
    ASSERT_TRUE(grabbed.ok());
    EXPECT_EQ((*grabbed)->sequence, 2u);
    EXPECT_EQ(target.droppedBeforeAttach(), 1u);
}

TEST(PushFrameTarget, AttachingMovesThePendingFrameAndSendsLaterOnesToTheConsumer) {
    PushFrameTarget target;
    target.publish(frameWithSequence(1), SteadyClock::now());
    target.publish(frameWithSequence(2), SteadyClock::now());
    auto consumer = std::make_shared<LatestFrameSlot>();
    target.attach(consumer);
    EXPECT_EQ(consumer->take(milliseconds(0)).frame->sequence, 2u);
    target.publish(frameWithSequence(3), SteadyClock::now());
    target.publish(frameWithSequence(4), SteadyClock::now());
    EXPECT_EQ(consumer->published(), 3u);
    EXPECT_EQ(consumer->dropped(), 1u);
    EXPECT_EQ(target.droppedBeforeAttach(), 1u) << "the consumer's drops are not the source's";
    // The source's grab() reads where the frames go now.
    const Result<FramePtr> grabbed = target.grab(milliseconds(0), "camera");
    ASSERT_TRUE(grabbed.ok());
    EXPECT_EQ((*grabbed)->sequence, 4u);
    target.publishEnd(makeError(ErrorCategory::Disconnected, "unplugged"));
    const LatestFrameSlot::Taken end = consumer->take(milliseconds(0));
    ASSERT_TRUE(end.end);
    EXPECT_EQ(end.end->category, ErrorCategory::Disconnected);
}

TEST(PushFrameTarget, ARestartClearsTheEndAndTheFrameOfTheOldFormat) {
    PushFrameTarget target;
    target.publish(frameWithSequence(1), SteadyClock::now());
    target.publishEnd(makeError(ErrorCategory::Fatal, "bad buffer"));
    target.restart();
    const Result<FramePtr> grabbed = target.grab(milliseconds(0), "camera");
    ASSERT_FALSE(grabbed.ok());
    EXPECT_EQ(grabbed.error().category, ErrorCategory::Timeout);
}

}  // namespace
}  // namespace microsteer::camera
