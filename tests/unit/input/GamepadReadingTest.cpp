// The gamepad's status line, for each state a poll can report.

#include "microsteer/input/GamepadReading.h"

#include <gtest/gtest.h>

namespace microsteer::input {
namespace {

TEST(GamepadReading, NoneConnectedOrAPadsName) {
    GamepadReading r;
    r.available = true;
    EXPECT_EQ(describeGamepad(r), "Gamepad: none");
    r.connected = true;
    r.name = "Xbox 360 Controller";
    EXPECT_EQ(describeGamepad(r), "Gamepad: Xbox 360 Controller");
    r.other_controllers = 1;
    EXPECT_EQ(describeGamepad(r), "Gamepad: Xbox 360 Controller (+1 more: STOP only)");
}

TEST(GamepadReading, WhatIsIgnoredOrRefusedIsSaid) {
    GamepadReading r;
    r.available = true;
    r.unmapped_joysticks = 2;
    r.refused_controllers = 1;
    r.refused_error = "Permission denied";
    EXPECT_EQ(describeGamepad(r),
              "Gamepad: none (2 joysticks without a controller mapping; 1 could not be opened: "
              "Permission denied)");
    r.unmapped_joysticks = 1;
    r.refused_controllers = 0;
    EXPECT_EQ(describeGamepad(r), "Gamepad: none (1 joystick without a controller mapping)");
}

TEST(GamepadReading, AnUnavailableSubsystemSaysWhy) {
    GamepadReading r;
    r.problem = "No such device";
    EXPECT_EQ(describeGamepad(r), "Gamepad: unavailable (No such device)");
    r.problem.clear();
    EXPECT_EQ(describeGamepad(r), "Gamepad: unavailable (unknown)");
}

TEST(GamepadReading, PressesCountSeparately) {
    ButtonPresses p;
    EXPECT_FALSE(p.any());
    p.stop = 1;
    EXPECT_TRUE(p.any());
}

}  // namespace
}  // namespace microsteer::input
