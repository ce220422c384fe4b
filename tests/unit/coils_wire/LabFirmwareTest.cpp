// The port of the lab's firmware (amplifier::LabFirmware) against values worked out by hand from
// main_new_arduino.ino and main2.ino: what its loop() makes of the slots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "microsteer/amplifier/AmplifierCore.h"
#include "microsteer/amplifier/LabFirmware.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace microsteer::amplifier {
namespace {

constexpr float kHalfPi = 1.57079632679f;

std::vector<std::uint8_t> floats(const std::vector<float>& v) {
    std::vector<std::uint8_t> out(4 * v.size());
    std::memcpy(out.data(), v.data(), out.size());
    return out;
}

// main_new's 17 slots with the given (index, value) pairs set.
std::vector<float> slots17(std::initializer_list<std::pair<int, float>> set) {
    std::vector<float> v(17, 0.0f);
    for (const auto& [i, x] : set)
        v[static_cast<std::size_t>(i)] = x;
    return v;
}

std::array<float, 6> duties(const LabFirmware& fw) {
    std::array<float, 6> d{};
    for (std::size_t k = 0; k < 6; ++k)
        d[k] = fw.coils()[k].duty;
    return d;
}

TEST(LabFirmware, MainNewDrivesTheCoilSlotsDirectlyAndConstrainsThem) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    // Bx = 0.9 in slot 1 is ignored: a coil slot is nonzero (line 680).
    fw.receive(floats(slots17({{1, 0.9f}, {11, 0.5f}, {12, -1.5f}, {16, 0.25f}})));
    fw.loop(0.0f);
    EXPECT_EQ(duties(fw), (std::array<float, 6>{0.5f, -1.0f, 0.0f, 0.0f, 0.0f, 0.25f}));
    EXPECT_EQ(fw.coils()[0].pwm, 127);  // trunc(0.5 * 255)
    EXPECT_EQ(fw.coils()[1].pwm, 255);
    EXPECT_EQ(fw.coils()[1].sign, -1);  // PWML leg
    EXPECT_EQ(fw.coils()[1].dir, -1);
    EXPECT_EQ(fw.coils()[2].dir, 1);  // zero: dir forced to +1
    EXPECT_DOUBLE_EQ(fw.coils()[1].signedFraction(), -1.0);
}

TEST(LabFirmware, MainNewUniformAndGradientFieldSlots) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    fw.receive(floats(slots17({{1, 0.5f}, {2, -0.25f}})));  // Bx, By; no coil slot
    fw.loop(0.0f);
    // set1(By) set2(Bx) set3(-By) set4(-Bx) set5(Bz) set6(-Bz), lines 745-750.
    EXPECT_EQ(duties(fw), (std::array<float, 6>{-0.25f, 0.5f, 0.25f, -0.5f, 0.0f, 0.0f}));
    fw.receive(floats(slots17({{1, -0.5f}, {8, 1.0f}})));  // gradient: Bx < 0 -> set4 only
    fw.loop(0.0f);
    EXPECT_FLOAT_EQ(fw.coils()[3].duty, -0.5f);
    EXPECT_FLOAT_EQ(fw.coils()[1].duty, 0.5f);  // coil2 keeps its last duty
    EXPECT_FLOAT_EQ(fw.coils()[0].duty, 0.0f);  // By == 0: set1(0), set3(0)
    EXPECT_FLOAT_EQ(fw.coils()[2].duty, 0.0f);
}

TEST(LabFirmware, MainNewRotatesTheFieldAboutTheAxisAtAlphaAndGamma) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    // amplitude 0.5, alpha 0, gamma pi/2 (axis +x), 1 Hz, psi pi/2 (no cone).
    fw.receive(floats(slots17({{0, 0.5f}, {5, kHalfPi}, {6, 1.0f}, {7, kHalfPi}})));
    fw.loop(0.0f);  // B = 0.5 (-cos0 cos(pi/2), 0, sin(pi/2)) = (0, 0, 0.5)
    EXPECT_NEAR(fw.coils()[4].duty, 0.5f, 1e-5);
    EXPECT_NEAR(fw.coils()[5].duty, -0.5f, 1e-5);
    EXPECT_NEAR(fw.coils()[0].duty, 0.0f, 1e-5);
    fw.loop(0.25f);  // wt = pi/2: B = 0.5 (sin0, -cos0, 0) = (0, -0.5, 0)
    EXPECT_NEAR(fw.coils()[0].duty, -0.5f, 1e-5);
    EXPECT_NEAR(fw.coils()[2].duty, 0.5f, 1e-5);
    EXPECT_NEAR(fw.coils()[4].duty, 0.0f, 1e-5);
}

TEST(LabFirmware, PsiZeroMakesNaNAndEveryCoilGoesOff) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    fw.receive(floats(slots17({{0, 0.5f}, {5, kHalfPi}, {6, 1.0f}})));  // psi = 0
    fw.loop(0.1f);
    for (const FirmwareCoilDrive& c : fw.coils()) {
        EXPECT_EQ(c.pwm, 0);
        EXPECT_EQ(c.sign, 0);
    }
}

TEST(LabFirmware, AShortPacketLeavesTheRestOfTheReceiveBuffer) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    fw.receive(floats(slots17({{11, 0.5f}})));
    fw.receive(floats({0.25f}));  // 4 bytes: only action[0] changes
    fw.loop(0.0f);
    EXPECT_FLOAT_EQ(fw.action(0), 0.25f);
    EXPECT_FLOAT_EQ(fw.coils()[0].duty, 0.5f);
}

TEST(LabFirmware, Main2HasNoConstrainAndItsYGradientIsTheOtherWayRound) {
    LabFirmware fw(LabFirmwareKind::Main2);
    fw.receive(floats({0.0f, 0.5f, 0.0f, 0, 0, 0, 0, 0, 1.0f, 0}));  // By 0.5, gradient
    fw.loop(0.0f);
    EXPECT_FLOAT_EQ(fw.coils()[2].duty, 0.5f);  // By > 0 -> set3(By), main2 lines 453-455
    EXPECT_FLOAT_EQ(fw.coils()[0].duty, 0.0f);
    fw.receive(floats({1.2f, 0.0f, 0.0f, 0, 0, 0, 0, 0, 0, 0}));  // Bx 1.2, uniform
    fw.loop(0.0f);
    EXPECT_FLOAT_EQ(fw.coils()[1].duty, 1.2f);  // not clipped
    EXPECT_EQ(fw.coils()[1].pwm, 306);
    EXPECT_DOUBLE_EQ(fw.coils()[1].signedFraction(), 1.0);  // a 16-bit timer stays HIGH
    EXPECT_EQ(fw.coils()[3].pwm, 306 & 0xFF);               // Timer2 wraps
}

TEST(LabFirmware, TheAcs712ReadingIsSignedByTheLastDuty) {
    LabFirmware fw(LabFirmwareKind::MainNewArduino);
    fw.receive(floats(slots17({{11, -0.2f}})));
    fw.loop(0.0f);
    EXPECT_NEAR(fw.reportedCurrent_A(0, 1.0, 0.0), -1.0, 0.03);  // one ADC step is 26 mA
    EXPECT_NEAR(fw.reportedCurrent_A(1, 0.0, 0.0), 0.0, 0.03);
}

TEST(LabFirmware, MainNewStreamsItsStatusEvery20MsAndMain2NeverSpeaks) {
    AmplifierConfig c;
    c.protocol = AmplifierProtocol::SerialTransfer;
    AmplifierCore main_new(c);
    c.protocol = AmplifierProtocol::SerialTransferMain2;
    AmplifierCore main2(c);
    std::size_t packets = 0;
    coils::serialtransfer::Decoder decoder;
    for (int ms = 0; ms <= 100; ++ms) {
        const auto now = std::chrono::microseconds(ms * 1000);
        main_new.tick(now);
        main2.tick(now);
        std::vector<coils::serialtransfer::Packet> out;
        decoder.feed(main_new.takeOutput(), out);
        packets += out.size();
        EXPECT_TRUE(main2.takeOutput().empty());
    }
    EXPECT_EQ(packets, 6u);  // 0, 20, 40, 60, 80, 100 ms, with nothing received
}

}  // namespace
}  // namespace microsteer::amplifier
