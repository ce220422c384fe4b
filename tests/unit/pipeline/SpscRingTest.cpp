// The loop's command path (issue 14.5): a bounded SPSC ring the loop drains without a lock,
// and the inbox in front of it that serialises several producers and refuses, never blocks,
// when full.

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "CommandInbox.h"
#include "SpscRing.h"

namespace microsteer::pipeline {
namespace {

TEST(SpscRing, HandsElementsOverInOrderAndRefusesWhenFull) {
    SpscRing<int, 4> ring;
    for (int i = 0; i < 4; ++i)
        EXPECT_TRUE(ring.tryPush(int{i}));
    EXPECT_FALSE(ring.tryPush(99));
    std::vector<int> seen;
    EXPECT_EQ(ring.drain([&](const int& v) { seen.push_back(v); }), 4u);
    EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(ring.drain([&](const int&) { ADD_FAILURE() << "nothing was pushed"; }), 0u);
    // Round and round: the indices wrap by masking.
    for (int round = 0; round < 10; ++round) {
        EXPECT_TRUE(ring.tryPush(int{round}));
        EXPECT_TRUE(ring.tryPush(round + 100));
        seen.clear();
        ring.drain([&](const int& v) { seen.push_back(v); });
        EXPECT_EQ(seen, (std::vector<int>{round, round + 100}));
    }
}

TEST(SpscRing, ARefusedElementIsLeftWithTheCaller) {
    SpscRing<std::unique_ptr<int>, 2> ring;
    EXPECT_TRUE(ring.tryPush(std::make_unique<int>(1)));
    EXPECT_TRUE(ring.tryPush(std::make_unique<int>(2)));
    auto third = std::make_unique<int>(3);
    EXPECT_FALSE(ring.tryPush(std::move(third)));
    ASSERT_NE(third, nullptr);
    EXPECT_EQ(*third, 3);
}

// A drained element stays in its slot until the producer's next push there replaces it: its
// destructor runs on the producer's thread, not the consumer's.
TEST(SpscRing, AnElementIsDestroyedByThePushThatReusesItsSlot) {
    SpscRing<std::shared_ptr<int>, 2> ring;
    auto first = std::make_shared<int>(1);
    std::weak_ptr<int> watch = first;
    EXPECT_TRUE(ring.tryPush(std::move(first)));
    ring.drain([](const std::shared_ptr<int>&) {});
    EXPECT_FALSE(watch.expired());  // the consumer freed nothing
    EXPECT_TRUE(ring.tryPush(std::make_shared<int>(2)));
    EXPECT_TRUE(ring.tryPush(std::make_shared<int>(3)));  // slot 0 again
    EXPECT_TRUE(watch.expired());
}

TEST(SpscRing, OneProducerAndOneConsumerThreadLoseAndReorderNothing) {
    constexpr int kCount = 200000;
    SpscRing<int, 64> ring;
    std::atomic<bool> wrong_order{false};
    std::thread consumer([&] {
        int expected = 0;
        while (expected < kCount) {
            ring.drain([&](const int& v) {
                if (v != expected)
                    wrong_order = true;
                ++expected;
            });
        }
    });
    for (int i = 0; i < kCount; ++i) {
        while (!ring.tryPush(int{i}))
            std::this_thread::yield();
    }
    consumer.join();
    EXPECT_FALSE(wrong_order);
}

TEST(CommandInbox, AFullInboxRefusesTheCommandWithAReasonAndTakesMoreOnceDrained) {
    CommandInbox inbox;
    for (std::size_t i = 0; i < CommandInbox::kCapacity; ++i)
        ASSERT_TRUE(inbox.post(SetTarget{LabVec_um{double(i), 0.0}}).ok());
    const Result<void> refused = inbox.post(Arm{});
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.error().category, ErrorCategory::Transient);
    EXPECT_NE(refused.error().message.find("command queue is full (64 commands not yet taken"),
              std::string::npos)
        << refused.error().message;
    double last_x = -1.0;
    EXPECT_EQ(
        inbox.drain([&](const LoopCommand& c) { last_x = std::get<SetTarget>(c).target_um.x; }),
        CommandInbox::kCapacity);
    EXPECT_EQ(last_x, double(CommandInbox::kCapacity - 1));
    EXPECT_TRUE(inbox.post(Arm{}).ok());
    EXPECT_EQ(
        inbox.drain([](const LoopCommand& c) { EXPECT_TRUE(std::holds_alternative<Arm>(c)); }), 1u);
}

// Several producer threads (the GUI thread and the device worker, say) against one consumer:
// every command arrives once, and each producer's commands in the order it sent them.
TEST(CommandInbox, SeveralProducersAreSerialisedAndEachKeepsItsOrder) {
    constexpr int kProducers = 3;
    constexpr int kEach = 20000;
    CommandInbox inbox;
    std::atomic<int> producers_done{0};
    std::vector<int> next(kProducers, 0);
    bool in_order = true;
    int received = 0;
    std::vector<std::thread> producers;
    for (int p = 0; p < kProducers; ++p) {
        producers.emplace_back([&, p] {
            for (int i = 0; i < kEach; ++i) {
                while (!inbox.post(SetTarget{LabVec_um{double(p), double(i)}}).ok())
                    std::this_thread::yield();
            }
            ++producers_done;
        });
    }
    while (received < kProducers * kEach) {
        inbox.drain([&](const LoopCommand& c) {
            const LabVec_um v = std::get<SetTarget>(c).target_um;
            const auto p = static_cast<std::size_t>(v.x);
            in_order = in_order && static_cast<int>(v.y) == next[p];
            ++next[p];
            ++received;
        });
    }
    for (std::thread& t : producers)
        t.join();
    EXPECT_TRUE(in_order);
    EXPECT_EQ(producers_done.load(), kProducers);
    EXPECT_EQ(received, kProducers * kEach);
}

}  // namespace
}  // namespace microsteer::pipeline
