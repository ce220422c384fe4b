// The host driver against the portable amplifier logic over an in-memory link: limits on the
// wire, safe stop from another thread, unplug, destructor, heartbeat.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "AmplifierDriverRig.h"

namespace {

using namespace std::chrono_literals;
using namespace microsteer;
using namespace microsteer::coils;
using namespace microsteer::test;

TEST(AmplifierDriverInMemory, CurrentsOnTheWireNeverExceedTheLimits) {
    AmplifierDriverOptions o;
    o.max_current_A.fill(3.0);  // narrower than the amplifier's 5 A: the host limit wins
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    EXPECT_DOUBLE_EQ(rig.driver->limits_A()[0], 3.0);
    ASSERT_TRUE(rig.driver->arm().ok());
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> current(-8.0, 8.0);
    int refused = 0;
    for (int k = 0; k < 300; ++k) {
        CoilCurrents_A c{};
        for (double& x : c)
            x = current(rng);
        if (k % 2 == 0) {
            for (double& x : c)
                x = std::clamp(x, -3.0, 3.0);  // half within, at the edges too
        }
        const auto r = rig.driver->apply(c);
        if (!r.ok()) {
            EXPECT_EQ(r.error().category, ErrorCategory::InvalidArgument);
            ++refused;
        }
        if (k % 10 == 0)
            std::this_thread::sleep_for(1ms);
    }
    EXPECT_GT(refused, 100);  // most unclamped random requests exceed 3 A somewhere
    rig.driver->safeStop();
    std::this_thread::sleep_for(50ms);
    std::size_t commands = 0;
    for (const auto& f : decodeV1(rig.link->written())) {
        if (f.type != v1::MessageType::SetCurrents)
            continue;
        ++commands;
        const auto mA6 = v1::decodeCurrents(f.payload);
        ASSERT_TRUE(mA6);
        for (std::int32_t mA : *mA6)
            EXPECT_LE(std::abs(mA), 3000);
    }
    EXPECT_GT(commands, 0u);
}

TEST(AmplifierDriverInMemory, SafeStopFromAnotherThreadPutsZerosAndDisarmOnTheWire) {
    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1, 1, 1, 1, 1, 1}).ok());
    ASSERT_TRUE(eventually(2s, [&] { return rig.driver->status().commanded_A[0] == 1.0; }));
    rig.link->written(true);
    std::thread([&] { rig.driver->safeStop(); }).join();
    EXPECT_FALSE(rig.driver->status().armed);  // at once: apply() is refused from now on
    EXPECT_FALSE(rig.driver->apply({1, 1, 1, 1, 1, 1}).ok());
    ASSERT_TRUE(eventually(2s, [&] {
        bool zeros = false, disarm = false;
        for (const auto& f : decodeV1(rig.link->written())) {
            if (f.type == v1::MessageType::SetCurrents &&
                *v1::decodeCurrents(f.payload) == v1::Milliamps6{}) {
                zeros = true;
            }
            disarm |= zeros && f.type == v1::MessageType::Disarm;  // zeros first, then DISARM
        }
        return disarm;
    }));
    EXPECT_TRUE(eventually(2s, [&] { return !rig.peer->armed(); }));
}

TEST(AmplifierDriverInMemory, HeartbeatKeepsTheAmplifierWatchdogFedBetweenFreshCommands) {
    AmplifierDriverOptions o;
    o.command_lifetime = 5s;  // generous: this test is about the heartbeat, not the lifetime
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    // Commands every 400 ms: twice the amplifier's 200 ms watchdog between two of them.
    for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(rig.driver->apply({0.5, 0, 0, 0, 0, 0}).ok());
        std::this_thread::sleep_for(400ms);
    }
    EXPECT_TRUE(rig.peer->armed());
    EXPECT_TRUE(rig.driver->status().armed);
}

// Issue 18: heartbeats only while the loop is alive. A loop that stops calling apply() (its
// camera stalled, its thread hung) must not leave the field on through the heartbeat.
TEST(AmplifierDriverInMemory, ACommandNotRefreshedWithinItsLifetimeIsZeroedAndHeartbeatsStop) {
    AmplifierDriverOptions o;
    o.command_lifetime = 300ms;
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1, 1, 1, 1, 1, 1}).ok());
    const auto last_apply = std::chrono::steady_clock::now();
    ASSERT_TRUE(eventually(5s, [&] { return !rig.driver->status().armed; }));
    const auto zeroed_after = std::chrono::steady_clock::now() - last_apply;
    EXPECT_GE(zeroed_after, 300ms);  // not before its lifetime
    const CoilStatus s = rig.driver->status();
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::StaleCommand), 0u);
    EXPECT_NE(s.message.find("no fresh command"), std::string::npos) << s.message;
    EXPECT_TRUE(eventually(2s, [&] { return !rig.peer->armed(); }));
    // Zeros, then DISARM on the wire, and no heartbeat after them.
    rig.link->written(true);
    std::this_thread::sleep_for(100ms);
    for (const auto& f : decodeV1(rig.link->written()))
        EXPECT_NE(f.type, v1::MessageType::Heartbeat);
    EXPECT_FALSE(rig.driver->apply({1, 1, 1, 1, 1, 1}).ok()) << "re-arming is explicit";
}

TEST(AmplifierDriverInMemory, UnplugIsReportedAsDisconnected) {
    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    rig.link->unplug();
    ASSERT_TRUE(eventually(2s, [&] { return !rig.driver->status().connected; }));
    const auto s = rig.driver->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(coils::CoilFault::LinkLost), 0u);
    EXPECT_EQ(rig.driver->apply({}).error().category, ErrorCategory::InvalidArgument);
    EXPECT_EQ(rig.driver->arm().error().category, ErrorCategory::Disconnected);
}

TEST(AmplifierDriverInMemory, StalledLinkTimesOutAndSafeStops) {
    AmplifierDriverOptions o;
    o.reply_timeout = 100ms;
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    rig.link->setStalled(true);
    ASSERT_TRUE(eventually(3s, [&] { return !rig.driver->status().armed; }));
    EXPECT_NE(
        rig.driver->status().fault_flags & static_cast<std::uint32_t>(coils::CoilFault::LinkLost),
        0u);
}

TEST(AmplifierDriverInMemory, NoAnswerAtAllFailsTheHandshakeWithAMessage) {
    auto link = std::make_shared<InMemoryLink>();  // nobody on the other side
    AmplifierDriverOptions o;
    o.handshake_timeout = 200ms;
    AmplifierDriver d(
        [link]() -> Result<std::unique_ptr<ByteTransport>> {
            return std::unique_ptr<ByteTransport>(std::make_unique<InMemoryTransport>(link));
        },
        WireProtocol::V1, serialtransfer::Layout::standard(), o, "nowhere");
    const auto r = d.waitConnected(5s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("HELLO"), std::string::npos) << r.error().message;
}

TEST(AmplifierDriverInMemory, DestructorSafeStops) {
    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({2, 0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(eventually(2s, [&] { return rig.driver->status().commanded_A[0] == 2.0; }));
    rig.driver.reset();
    const auto frames = decodeV1(rig.link->written());
    ASSERT_GE(frames.size(), 2u);
    EXPECT_EQ(frames.back().type, v1::MessageType::Disarm);
    EXPECT_FALSE(rig.peer->armed());
}

TEST(AmplifierDriverInMemory, TheIoThreadSaysHowItIsScheduled) {
    // By default it asks for real-time priority; granted or refused, it says which.
    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    EXPECT_EQ(rig.driver->ioThreadScheduling().rfind("amplifier I/O thread: ", 0), 0u)
        << rig.driver->ioThreadScheduling();
    AmplifierDriverOptions normal;
    normal.io_thread_priority = 0;
    Rig plain(WireProtocol::V1, normal);
    ASSERT_TRUE(plain.driver->waitConnected(5s).ok());
    EXPECT_EQ(plain.driver->ioThreadScheduling(), "");
}

TEST(AmplifierDriverInMemory, SerialTransferStopSendsAZeroCommand) {
    Rig rig(WireProtocol::SerialTransfer);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1.5, 0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return std::abs(rig.peer->amp.output_A()[0] - 1.5) <= 5.0 / 255;  // one PWM step
    }));
    rig.driver->safeStop();
    EXPECT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return rig.peer->amp.output_A()[0] == 0.0;
    }));
}

// The host's currents reach the lab firmware's coils as duty cycles, in its coil order and with
// its signs: what its set1..set6 do with them is what the coils carry.
TEST(AmplifierDriverInMemory, SerialTransferDrivesTheFirmwaresCoilsByDutyCycle) {
    AmplifierDriverOptions o;
    o.full_scale_A.fill(2.0);
    Rig rig(WireProtocol::SerialTransfer, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    EXPECT_DOUBLE_EQ(rig.driver->limits_A()[0], 2.0);  // never above the full scale
    ASSERT_TRUE(rig.driver->arm().ok());
    const CoilCurrents_A wanted{0.5, -1.0, 1.5, 0.0, 0.25, -2.0};
    ASSERT_TRUE(rig.driver->apply(wanted).ok());
    ASSERT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return rig.peer->amp.labFirmware()->coils()[0].duty != 0.0f;
    }));
    const std::lock_guard lock(rig.peer->mutex);
    const auto& coils = rig.peer->amp.labFirmware()->coils();
    // coil1 +Y = +i(+y)/2, coil2 +X = +i(+x)/2, coil3 -Y = -i(-y)/2, coil4 -X = -i(-x)/2,
    // coil5 +Z = +i(+z)/2, coil6 -Z = -i(-z)/2.
    const std::array<float, 6> duty{0.75f, 0.25f, 0.0f, 0.5f, 0.125f, 1.0f};
    for (std::size_t k = 0; k < 6; ++k)
        EXPECT_FLOAT_EQ(coils[k].duty, duty[k]) << "coil" << k + 1;
    EXPECT_EQ(coils[0].pwm, 191);  // trunc(0.75 * 255)
    EXPECT_EQ(coils[5].pwm, 255);
    for (std::size_t i = 0; i < kCoilCount; ++i)  // within one PWM step of full scale
        EXPECT_NEAR(rig.peer->amp.output_A()[i], wanted[i], 2.0 / 255 + 1e-9) << i;
}

// main_new_arduino's currents come every 20 ms whatever the host sends: status, never an
// answer. When they stop for status_timeout, that is a fault that zeroes.
TEST(AmplifierDriverInMemory, SerialTransferStatusStreamThatStopsIsAFaultThatZeroes) {
    Rig rig(WireProtocol::SerialTransfer);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1.0, 1.0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(rig.driver->queryStatus(2s).ok());  // its next streamed status
    std::this_thread::sleep_for(100ms);
    EXPECT_TRUE(rig.driver->status().armed) << rig.driver->status().message;
    rig.peer->mute.store(true);
    ASSERT_TRUE(eventually(5s, [&] { return !rig.driver->status().armed; }));
    const CoilStatus s = rig.driver->status();
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::LinkLost), 0u);
    EXPECT_NE(s.message.find("no status from the firmware"), std::string::npos) << s.message;
    EXPECT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return rig.peer->amp.output_A()[0] == 0.0;
    }));
}

// main2 never replies: the link connects on an open port, says nothing is confirmed, and
// drives the pairs through the field slots.
TEST(AmplifierDriverInMemory, Main2IsUnconfirmedAndDrivesPairsThroughTheFieldSlots) {
    AmplifierDriverOptions o;
    o.full_scale_A.fill(2.0);
    Rig rig(WireProtocol::SerialTransferMain2, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    EXPECT_NE(rig.driver->status().message.find("nothing the coils do is confirmed"),
              std::string::npos)
        << rig.driver->status().message;
    EXPECT_NE(rig.driver->describe().find("unconfirmed"), std::string::npos);
    EXPECT_FALSE(rig.driver->queryStatus(1s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1.0, 1.0, -0.5, -0.5, 0.0, 0.0}).ok());
    ASSERT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return rig.peer->amp.labFirmware()->coils()[1].duty != 0.0f;
    }));
    {
        const std::lock_guard lock(rig.peer->mutex);
        EXPECT_TRUE(rig.peer->amp.takeOutput().empty());  // not a byte back
        const auto& coils = rig.peer->amp.labFirmware()->coils();
        EXPECT_FLOAT_EQ(coils[1].duty, 0.5f);    // set2(Bx)
        EXPECT_FLOAT_EQ(coils[3].duty, -0.5f);   // set4(-Bx)
        EXPECT_FLOAT_EQ(coils[0].duty, -0.25f);  // set1(By)
        EXPECT_FLOAT_EQ(coils[2].duty, 0.25f);   // set3(-By)
    }
    rig.driver->safeStop();
    EXPECT_TRUE(eventually(2s, [&] {
        const std::lock_guard lock(rig.peer->mutex);
        return rig.peer->amp.output_A()[0] == 0.0 && rig.peer->amp.output_A()[2] == 0.0;
    }));
}

}  // namespace
