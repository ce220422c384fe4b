// The amplifier driver's I/O thread as a state machine (AmplifierIoState): each transition
// against the portable amplifier logic over an in-memory link, and what each leaves on the
// wire. Every way out of Armed ends in zeros and DISARM; a fault latches until an arm request.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "AmplifierDriverRig.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace {

using namespace std::chrono_literals;
using namespace microsteer;
using namespace microsteer::coils;
using namespace microsteer::test;

bool inState(const AmplifierDriver& d, AmplifierIoState s) {
    return eventually(3s, [&] { return d.ioState() == s; });
}

// Whether the wire shows a SET_CURRENTS of zeros and, after it, a DISARM.
bool zerosThenDisarm(const std::vector<std::uint8_t>& written) {
    bool zeros = false;
    for (const v1::Frame& f : decodeV1(written)) {
        if (f.type == v1::MessageType::SetCurrents &&
            *v1::decodeCurrents(f.payload) == v1::Milliamps6{})
            zeros = true;
        if (zeros && f.type == v1::MessageType::Disarm)
            return true;
    }
    return false;
}

bool hasDisarm(const std::vector<std::uint8_t>& written) {
    for (const v1::Frame& f : decodeV1(written)) {
        if (f.type == v1::MessageType::Disarm)
            return true;
    }
    return false;
}

TEST(AmplifierIoState, ConnectsDisarmedArmsAndAStopGoesBackToDisarmedWithZerosThenDisarm) {
    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(inState(*rig.driver, AmplifierIoState::Disarmed))
        << toString(rig.driver->ioState());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(inState(*rig.driver, AmplifierIoState::Armed));
    ASSERT_TRUE(rig.driver->apply({1, 0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(eventually(2s, [&] { return rig.driver->status().commanded_A[0] == 1.0; }));

    rig.link->written(true);
    rig.driver->safeStop();
    EXPECT_TRUE(inState(*rig.driver, AmplifierIoState::Disarmed))
        << toString(rig.driver->ioState());
    EXPECT_TRUE(eventually(2s, [&] { return zerosThenDisarm(rig.link->written()); }));
    EXPECT_EQ(rig.driver->status().fault_flags, 0u) << "a stop is no fault";

    // A stop while disarmed still says DISARM (and stays Disarmed).
    rig.link->written(true);
    rig.driver->safeStop();
    EXPECT_TRUE(eventually(2s, [&] { return hasDisarm(rig.link->written()); }));
    EXPECT_EQ(rig.driver->ioState(), AmplifierIoState::Disarmed);
}

TEST(AmplifierIoState, AnAmplifierFaultWhileArmedGoesToFaultWithZerosThenDisarmUntilAnArm) {
    AmplifierDriverOptions o;
    o.command_lifetime = 10s;  // the fault here is the amplifier's, not a stale command
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({1, 0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(eventually(2s, [&] { return rig.driver->status().commanded_A[0] == 1.0; }));
    rig.link->written(true);
    {
        const std::lock_guard lock(rig.peer->mutex);
        rig.peer->amp.injectOvercurrentAt(rig.peer->now(), 0);
    }
    ASSERT_TRUE(inState(*rig.driver, AmplifierIoState::Fault)) << toString(rig.driver->ioState());
    const CoilStatus s = rig.driver->status();
    EXPECT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::Overcurrent), 0u);
    EXPECT_NE(s.message.find("flags 0x"), std::string::npos) << s.message;
    EXPECT_TRUE(eventually(2s, [&] { return zerosThenDisarm(rig.link->written()); }));
    EXPECT_FALSE(rig.driver->apply({1, 0, 0, 0, 0, 0}).ok()) << "re-arming is explicit";

    // A stop in Fault says DISARM again and leaves the fault latched.
    rig.link->written(true);
    rig.driver->safeStop();
    EXPECT_TRUE(eventually(2s, [&] { return hasDisarm(rig.link->written()); }));
    EXPECT_EQ(rig.driver->ioState(), AmplifierIoState::Fault);
    EXPECT_NE(rig.driver->status().fault_flags, 0u);

    // An arm request acknowledges the fault: Armed again, the flags cleared.
    ASSERT_TRUE(rig.driver->arm().ok());
    EXPECT_TRUE(inState(*rig.driver, AmplifierIoState::Armed)) << toString(rig.driver->ioState());
    EXPECT_EQ(rig.driver->status().fault_flags, 0u);
}

TEST(AmplifierIoState, AStaleCommandWhileArmedIsAFault) {
    AmplifierDriverOptions o;
    o.command_lifetime = 200ms;
    Rig rig(WireProtocol::V1, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    ASSERT_TRUE(rig.driver->apply({0.5, 0, 0, 0, 0, 0}).ok());
    ASSERT_TRUE(inState(*rig.driver, AmplifierIoState::Fault)) << toString(rig.driver->ioState());
    EXPECT_NE(
        rig.driver->status().fault_flags & static_cast<std::uint32_t>(CoilFault::StaleCommand), 0u);
    EXPECT_TRUE(zerosThenDisarm(rig.link->written()));
}

TEST(AmplifierIoState, AFailedHandshakeAndAnUnplugEndInStopped) {
    auto nobody = std::make_shared<InMemoryLink>();
    AmplifierDriverOptions o;
    o.handshake_timeout = 200ms;
    AmplifierDriver lonely(
        [nobody]() -> Result<std::unique_ptr<ByteTransport>> {
            return std::unique_ptr<ByteTransport>(std::make_unique<InMemoryTransport>(nobody));
        },
        WireProtocol::V1, serialtransfer::Layout::standard(), o, "nowhere");
    EXPECT_FALSE(lonely.waitConnected(5s).ok());
    EXPECT_TRUE(inState(lonely, AmplifierIoState::Stopped)) << toString(lonely.ioState());

    Rig rig(WireProtocol::V1);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    rig.link->unplug();
    EXPECT_TRUE(inState(*rig.driver, AmplifierIoState::Stopped)) << toString(rig.driver->ioState());
    EXPECT_FALSE(rig.driver->status().armed);
    EXPECT_FALSE(rig.driver->status().connected);
}

// The lab firmware has no watchdog: in Fault (its status stream stopped) the host keeps
// sending zeros, and an arm request goes straight to Armed (no ARM on its wire).
TEST(AmplifierIoState, SerialTransferInFaultKeepsSendingZerosAndArmsAtOnce) {
    AmplifierDriverOptions o;
    o.command_lifetime = 10s;  // the fault here is the silence, not a stale command
    Rig rig(WireProtocol::SerialTransfer, o);
    ASSERT_TRUE(rig.driver->waitConnected(5s).ok());
    ASSERT_TRUE(rig.driver->arm().ok());
    EXPECT_TRUE(rig.driver->status().armed) << "armed on return: no ARM on its wire";
    EXPECT_TRUE(inState(*rig.driver, AmplifierIoState::Armed)) << toString(rig.driver->ioState());
    ASSERT_TRUE(rig.driver->apply({1.0, 0, 0, 0, 0, 0}).ok());
    rig.peer->mute.store(true);
    ASSERT_TRUE(inState(*rig.driver, AmplifierIoState::Fault)) << toString(rig.driver->ioState());
    EXPECT_NE(rig.driver->status().fault_flags & static_cast<std::uint32_t>(CoilFault::LinkLost),
              0u);
    rig.link->written(true);
    std::this_thread::sleep_for(100ms);  // five status periods: zeros go out on each
    serialtransfer::Decoder decoder;
    std::vector<serialtransfer::Packet> packets;
    decoder.feed(rig.link->written(), packets);
    ASSERT_FALSE(packets.empty()) << "zeros repeated while in Fault";
    const std::lock_guard lock(rig.peer->mutex);
    for (const auto& coil : rig.peer->amp.labFirmware()->coils())
        EXPECT_EQ(coil.duty, 0.0f);
}

}  // namespace
