// The gamepad poller on SDL's virtual joysticks (no /dev/input needed): no device is a state,
// a pad attached after start is picked up and a removed one lets go, the left stick's
// direction in the lab frame (up = +90°) and its dead zone, each button press counted once,
// and a second pad whose STOP counts while its stick and Arm do not.

#include "microsteer/input/Gamepad.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "support/VirtualGamepad.h"

namespace microsteer::input {
namespace {

using microsteer::test::VirtualGamepad;

class GamepadTest : public ::testing::Test {
  protected:
    void SetUp() override {
        // A real joystick on the machine would be found before the virtual ones.
        const int present = microsteer::test::sdlJoysticksPresent();
        if (present != 0)
            GTEST_SKIP() << "SDL sees " << present << " joystick(s) already: these tests count "
                         << "virtual pads on a machine without one";
    }
};

// Full tilt towards deg (lab frame), as raw axes: x right, y down.
void tilt(VirtualGamepad& pad, double deg, double fraction = 1.0) {
    const double a = deg * std::numbers::pi / 180.0;
    pad.setLeftStick(static_cast<int>(std::lround(32767.0 * fraction * std::cos(a))),
                     static_cast<int>(std::lround(-32767.0 * fraction * std::sin(a))));
}

TEST_F(GamepadTest, NoDeviceIsAStateNotAnError) {
    Gamepad gamepad;
    ASSERT_TRUE(gamepad.available());
    const GamepadReading r = gamepad.poll();
    EXPECT_TRUE(r.available);
    EXPECT_TRUE(r.problem.empty());
    EXPECT_FALSE(r.connected);
    EXPECT_FALSE(r.left_stick.direction_deg.has_value());
    EXPECT_FALSE(r.presses.any());
    EXPECT_EQ(describeGamepad(r), "Gamepad: none");
}

TEST_F(GamepadTest, APadAttachedAfterStartIsPickedUpAndARemovedOneLetsGo) {
    Gamepad gamepad;
    EXPECT_FALSE(gamepad.poll().connected);
    {
        VirtualGamepad pad("Virtual test pad");
        ASSERT_TRUE(pad.attached()) << pad.error();
        const GamepadReading r = gamepad.poll();
        EXPECT_TRUE(r.connected);
        EXPECT_EQ(r.name, "Virtual test pad");
        EXPECT_EQ(describeGamepad(r), "Gamepad: Virtual test pad");
        tilt(pad, 90.0);
        ASSERT_TRUE(gamepad.poll().left_stick.direction_deg.has_value());
        pad.detach();
        const GamepadReading gone = gamepad.poll();
        EXPECT_TRUE(gone.available);
        EXPECT_FALSE(gone.connected);
        EXPECT_FALSE(gone.left_stick.direction_deg.has_value());
        EXPECT_EQ(describeGamepad(gone), "Gamepad: none");
    }
    // Plugged in again: picked up again.
    VirtualGamepad again("Second life");
    ASSERT_TRUE(again.attached()) << again.error();
    const GamepadReading back = gamepad.poll();
    EXPECT_TRUE(back.connected);
    EXPECT_EQ(back.name, "Second life");
}

TEST_F(GamepadTest, TheLeftStickGivesTheLabDirectionWithUpAtPlusNinety) {
    VirtualGamepad pad;
    ASSERT_TRUE(pad.attached()) << pad.error();
    Gamepad gamepad;
    // Straight up on the stick: the controller reports y = -32768.
    pad.setLeftStick(0, -32768);
    GamepadReading r = gamepad.poll();
    ASSERT_TRUE(r.connected);
    ASSERT_TRUE(r.left_stick.direction_deg.has_value());
    EXPECT_NEAR(*r.left_stick.direction_deg, 90.0, 1e-9);
    EXPECT_DOUBLE_EQ(r.left_stick.deflection, 1.0);
    for (double deg : {0.0, 30.0, 135.0, 180.0, -45.0, -90.0, -150.0}) {
        tilt(pad, deg);
        r = gamepad.poll();
        ASSERT_TRUE(r.left_stick.direction_deg.has_value()) << deg;
        // Raw axes are whole numbers of 1/32767: a few thousandths of a degree.
        EXPECT_NEAR(*r.left_stick.direction_deg, deg, 0.01) << deg;
    }
    // The right stick is not the field.
    pad.setLeftStick(0, 0);
    pad.setAxis(SDL_CONTROLLER_AXIS_RIGHTX, 32767);
    EXPECT_FALSE(gamepad.poll().left_stick.direction_deg.has_value());
}

TEST_F(GamepadTest, TheDeadZoneIsAQuarterOfFullTilt) {
    VirtualGamepad pad;
    ASSERT_TRUE(pad.attached()) << pad.error();
    Gamepad gamepad;
    tilt(pad, 60.0, 0.2);
    GamepadReading r = gamepad.poll();
    EXPECT_FALSE(r.left_stick.direction_deg.has_value());
    EXPECT_EQ(r.left_stick.deflection, 0.0);
    tilt(pad, 60.0, 0.625);
    r = gamepad.poll();
    ASSERT_TRUE(r.left_stick.direction_deg.has_value());
    EXPECT_NEAR(*r.left_stick.direction_deg, 60.0, 0.01);
    EXPECT_NEAR(r.left_stick.deflection, 0.5, 1e-3);
    // Another dead zone when asked for.
    Gamepad stiff(GamepadOptions{0.7});
    EXPECT_FALSE(stiff.poll().left_stick.direction_deg.has_value());
}

TEST_F(GamepadTest, EachPressCountsOnceAtItsEdge) {
    VirtualGamepad pad;
    ASSERT_TRUE(pad.attached()) << pad.error();
    Gamepad gamepad;
    ASSERT_TRUE(gamepad.poll().connected);
    pad.setButton(SDL_CONTROLLER_BUTTON_A, true);
    GamepadReading r = gamepad.poll();
    EXPECT_EQ(r.presses.arm, 1);
    EXPECT_EQ(r.presses.stop, 0);
    EXPECT_EQ(r.presses.disarm, 0);
    // Held: no second press.
    EXPECT_EQ(gamepad.poll().presses.arm, 0);
    pad.setButton(SDL_CONTROLLER_BUTTON_A, false);
    EXPECT_FALSE(gamepad.poll().presses.any());
    pad.setButton(SDL_CONTROLLER_BUTTON_A, true);
    EXPECT_EQ(gamepad.poll().presses.arm, 1);
    pad.setButton(SDL_CONTROLLER_BUTTON_A, false);

    pad.setButton(SDL_CONTROLLER_BUTTON_B, true);
    r = gamepad.poll();
    EXPECT_EQ(r.presses.stop, 1);
    EXPECT_EQ(r.presses.arm, 0);
    pad.setButton(SDL_CONTROLLER_BUTTON_B, false);
    pad.setButton(SDL_CONTROLLER_BUTTON_BACK, true);
    r = gamepad.poll();
    EXPECT_EQ(r.presses.disarm, 1);
    EXPECT_EQ(r.presses.stop, 0);
    pad.setButton(SDL_CONTROLLER_BUTTON_BACK, false);
    // The others do nothing.
    for (auto b : {SDL_CONTROLLER_BUTTON_X, SDL_CONTROLLER_BUTTON_Y, SDL_CONTROLLER_BUTTON_START})
        pad.setButton(b, true);
    EXPECT_FALSE(gamepad.poll().presses.any());
}

TEST_F(GamepadTest, ASecondPadOnlyStopsUntilTheFirstGoes) {
    auto first = std::make_unique<VirtualGamepad>("First pad");
    ASSERT_TRUE(first->attached()) << first->error();
    Gamepad gamepad;
    ASSERT_TRUE(gamepad.poll().connected);
    VirtualGamepad second("Second pad");
    ASSERT_TRUE(second.attached()) << second.error();
    GamepadReading r = gamepad.poll();
    EXPECT_EQ(r.name, "First pad");
    EXPECT_EQ(r.other_controllers, 1);
    EXPECT_EQ(describeGamepad(r), "Gamepad: First pad (+1 more: STOP only)");
    tilt(second, 90.0);
    second.setButton(SDL_CONTROLLER_BUTTON_A, true);
    r = gamepad.poll();
    EXPECT_FALSE(r.left_stick.direction_deg.has_value());
    EXPECT_EQ(r.presses.arm, 0);
    second.setButton(SDL_CONTROLLER_BUTTON_B, true);
    EXPECT_EQ(gamepad.poll().presses.stop, 1);
    second.setButton(SDL_CONTROLLER_BUTTON_A, false);
    second.setButton(SDL_CONTROLLER_BUTTON_B, false);
    gamepad.poll();
    // The first one unplugged: the second takes over, stick and all.
    first.reset();
    r = gamepad.poll();
    EXPECT_TRUE(r.connected);
    EXPECT_EQ(r.name, "Second pad");
    EXPECT_EQ(r.other_controllers, 0);
    ASSERT_TRUE(r.left_stick.direction_deg.has_value());
    EXPECT_NEAR(*r.left_stick.direction_deg, 90.0, 0.01);
    second.setButton(SDL_CONTROLLER_BUTTON_A, true);
    EXPECT_EQ(gamepad.poll().presses.arm, 1);
}

TEST_F(GamepadTest, AJoystickWithoutAControllerMappingIsNamedAndIgnored) {
    ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_JOYSTICK), 0);
    SDL_VirtualJoystickDesc desc{};
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
    desc.naxes = 2;
    desc.nbuttons = 1;
    desc.name = "Flight stick";
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    ASSERT_GE(index, 0) << SDL_GetError();
    {
        Gamepad gamepad;
        const GamepadReading r = gamepad.poll();
        EXPECT_FALSE(r.connected);
        EXPECT_EQ(r.unmapped_joysticks, 1);
        EXPECT_EQ(describeGamepad(r), "Gamepad: none (1 joystick without a controller mapping)");
    }
    SDL_JoystickDetachVirtual(index);
    SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
}

TEST_F(GamepadTest, PadsComeAndGoAcrossGamepadsOfOneProcess) {
    // SDL counts its inits: a Gamepad ending does not take SDL from under the next one.
    { Gamepad a; }
    VirtualGamepad pad;
    ASSERT_TRUE(pad.attached()) << pad.error();
    Gamepad b;
    EXPECT_TRUE(b.poll().connected);
}

}  // namespace
}  // namespace microsteer::input
