// The one frame hand-over (LatestFrameSlot): the newest frame wins and every frame replaced
// untaken is counted; a consumer waits with a timeout and is woken by a frame, by the end of
// the stream or by interrupt(); a push source's pending frame and end move into the slot of
// the consumer that attaches.

#include "microsteer/camera/LatestFrameSlot.h"

#include <gtest/gtest.h>

#include <future>
#include <thread>

namespace microsteer::camera {
namespace {

using std::chrono::milliseconds;

FramePtr frameWithSequence(std::uint64_t sequence) {
    auto f = std::make_shared<Frame>();
    f->sequence = sequence;
    return f;
}

SteadyTime timeAt(int ms) {
    return SteadyTime{} + milliseconds(ms);
}

// A take() that waits far longer than any test: it returns early only if woken.
std::future<LatestFrameSlot::Taken> waitingTake(LatestFrameSlot& slot) {
    return std::async(std::launch::async, [&slot] { return slot.take(std::chrono::hours(1)); });
}

TEST(LatestFrameSlot, KeepsOnlyTheNewestAndCountsEveryReplacedFrame) {
    LatestFrameSlot slot;
    EXPECT_FALSE(slot.publish(frameWithSequence(1), timeAt(1)));
    EXPECT_TRUE(slot.publish(frameWithSequence(2), timeAt(2)));
    EXPECT_TRUE(slot.publish(frameWithSequence(3), timeAt(3)));
    const LatestFrameSlot::Taken taken = slot.take(milliseconds(0));
    ASSERT_TRUE(taken.frame);
    EXPECT_EQ(taken.frame->sequence, 3u);
    EXPECT_EQ(taken.available_at, timeAt(3)) << "the newest frame's own time";
    EXPECT_FALSE(taken.end);
    EXPECT_EQ(slot.dropped(), 2u);
    EXPECT_EQ(slot.published(), 3u);
    // Taken: nothing newer, so the next take times out empty.
    EXPECT_FALSE(slot.take(milliseconds(0)).frame);
    EXPECT_FALSE(slot.publish(frameWithSequence(4), timeAt(4))) << "the slot was empty";
    EXPECT_EQ(slot.dropped(), 2u);
}

TEST(LatestFrameSlot, AnEmptySlotTimesOutAndGrabNamesTheSource) {
    LatestFrameSlot slot;
    const LatestFrameSlot::Taken taken = slot.take(milliseconds(5));
    EXPECT_FALSE(taken.frame);
    EXPECT_FALSE(taken.end);
    const Result<FramePtr> grabbed = slot.grab(milliseconds(5), "camera X");
    ASSERT_FALSE(grabbed.ok());
    EXPECT_EQ(grabbed.error().category, ErrorCategory::Timeout);
    EXPECT_NE(grabbed.error().message.find("camera X"), std::string::npos);
}

TEST(LatestFrameSlot, AFrameWakesAWaitingConsumer) {
    LatestFrameSlot slot;
    auto waiting = waitingTake(slot);
    std::this_thread::sleep_for(milliseconds(20));
    slot.publish(frameWithSequence(7), timeAt(7));
    ASSERT_EQ(waiting.wait_for(std::chrono::seconds(30)), std::future_status::ready);
    const LatestFrameSlot::Taken taken = waiting.get();
    ASSERT_TRUE(taken.frame);
    EXPECT_EQ(taken.frame->sequence, 7u);
}

TEST(LatestFrameSlot, APendingFrameComesBeforeTheEndAndTheEndStays) {
    LatestFrameSlot slot;
    slot.publish(frameWithSequence(1), timeAt(1));
    slot.publishEnd(makeError(ErrorCategory::Disconnected, "gone"));
    EXPECT_TRUE(slot.grab(milliseconds(0), "t").ok()) << "the frame before the end";
    for (int i = 0; i < 2; ++i) {
        const LatestFrameSlot::Taken taken = slot.take(milliseconds(0));
        EXPECT_FALSE(taken.frame);
        ASSERT_TRUE(taken.end);
        EXPECT_EQ(taken.end->category, ErrorCategory::Disconnected);
        const Result<FramePtr> grabbed = slot.grab(milliseconds(0), "t");
        ASSERT_FALSE(grabbed.ok());
        EXPECT_EQ(grabbed.error().message, "gone");
    }
    slot.clearEnd();
    EXPECT_FALSE(slot.take(milliseconds(0)).end);
}

TEST(LatestFrameSlot, TheEndWakesAWaitingConsumer) {
    LatestFrameSlot slot;
    auto waiting = waitingTake(slot);
    slot.publishEnd(makeError(ErrorCategory::EndOfStream, "done"));
    ASSERT_EQ(waiting.wait_for(std::chrono::seconds(30)), std::future_status::ready);
    const LatestFrameSlot::Taken taken = waiting.get();
    ASSERT_TRUE(taken.end);
    EXPECT_EQ(taken.end->category, ErrorCategory::EndOfStream);
}

TEST(LatestFrameSlot, InterruptWakesAWaitingConsumerAndLaterTakesReturnAtOnce) {
    LatestFrameSlot slot;
    auto waiting = waitingTake(slot);
    std::this_thread::sleep_for(milliseconds(20));
    slot.interrupt();
    const bool woken = waiting.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
    if (!woken)
        slot.publish(frameWithSequence(0), timeAt(0));  // release it, so the test can end
    ASSERT_TRUE(woken) << "interrupt() did not wake the consumer";
    const LatestFrameSlot::Taken taken = waiting.get();
    EXPECT_FALSE(taken.frame);
    EXPECT_FALSE(taken.end);
    auto later = waitingTake(slot);
    const bool at_once = later.wait_for(std::chrono::seconds(30)) == std::future_status::ready;
    if (!at_once)
        slot.publish(frameWithSequence(0), timeAt(0));
    EXPECT_TRUE(at_once) << "a take() after interrupt() waited";
}

TEST(LatestFrameSlot, ADiscardedFrameIsNotADrop) {
    LatestFrameSlot slot;
    slot.publish(frameWithSequence(1), timeAt(1));
    slot.discardPending();
    EXPECT_FALSE(slot.take(milliseconds(0)).frame);
    EXPECT_EQ(slot.dropped(), 0u);
}

TEST(LatestFrameSlot, HandOverMovesThePendingFrameAndTheEndIntoTheConsumersSlot) {
    LatestFrameSlot own;
    LatestFrameSlot consumer;
    own.publish(frameWithSequence(4), timeAt(4));
    own.publish(frameWithSequence(5), timeAt(5));
    own.publishEnd(makeError(ErrorCategory::Disconnected, "unplugged"));
    own.handOverTo(consumer);
    EXPECT_FALSE(own.take(milliseconds(0)).frame);
    EXPECT_FALSE(own.take(milliseconds(0)).end);
    const LatestFrameSlot::Taken frame = consumer.take(milliseconds(0));
    ASSERT_TRUE(frame.frame);
    EXPECT_EQ(frame.frame->sequence, 5u);
    EXPECT_EQ(frame.available_at, timeAt(5));
    const LatestFrameSlot::Taken end = consumer.take(milliseconds(0));
    ASSERT_TRUE(end.end);
    EXPECT_EQ(end.end->message, "unplugged");
    // The drop happened in the source's slot and is counted there, once.
    EXPECT_EQ(own.dropped(), 1u);
    EXPECT_EQ(consumer.dropped(), 0u);
    EXPECT_EQ(consumer.published(), 1u);
}

TEST(LatestFrameSlot, PublishIfFirstFillsOnlyASlotThatNeverHadAFrame) {
    LatestFrameSlot fresh;
    EXPECT_TRUE(fresh.publishIfFirst(frameWithSequence(0), timeAt(0)));
    EXPECT_EQ(fresh.take(milliseconds(0)).frame->sequence, 0u);
    LatestFrameSlot used;
    used.publish(frameWithSequence(9), timeAt(9));
    EXPECT_FALSE(used.publishIfFirst(frameWithSequence(0), timeAt(0)));
    EXPECT_EQ(used.take(milliseconds(0)).frame->sequence, 9u) << "the newer frame stays";
    EXPECT_FALSE(used.publishIfFirst(frameWithSequence(0), timeAt(0))) << "taken, still had one";
    EXPECT_EQ(used.dropped(), 0u);
}

}  // namespace
}  // namespace microsteer::camera
