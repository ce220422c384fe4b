#pragma once
// microsteer's coil channels on the lab's board (MicroRoboScopeFinal, main_new_arduino): which
// of its coils 1..6 each channel is, and the sign its duty gets. Portable C++14 (see
// V1FrameParser.h); the firmware's HAL turns lab coils into pins.
//
// main_new_arduino numbers its coils 1 +Y, 2 +X, 3 -Y, 4 -X, 5 +Z, 6 -Z; microsteer's channels
// are +x, -x, +y, -y, +z, -z. Its uniform field is set1(By) set2(Bx) set3(-By) set4(-Bx)
// set5(Bz) set6(-Bz): the coil on the negative side of a pair takes the opposite duty for the
// same field. In microsteer's model both coils of a pair carry a positive current for a
// positive field (ActuationModel::idealHelmholtz), so the negative-side coils' duty is negated.

#include <stddef.h>
#include <stdint.h>

#include "microsteer/amplifier/portable/HBridgeDrive.h"

namespace microsteer {
namespace amplifier {
namespace portable {

struct LabCoil {
    uint8_t number;    // main_new_arduino's coil 1..6 (its set1..set6, ACS712 on A0..A5)
    int8_t duty_sign;  // lab duty = duty_sign * current / full scale
};

// `channel` 0..5 in microsteer's order; anything else is channel 0's coil with sign 0 (the
// caller's bug must not energise a coil).
LabCoil labCoilFor(size_t channel);

// The bridge legs for a channel's current: hBridgeDriveFor of the signed current.
HBridgeDrive labBridgeDriveFor(size_t channel, double current_A, double full_scale_A);

// A lab coil's sensor reading (acs712Current_A, signed by that coil's duty) in the channel's
// sign convention.
double channelCurrentFromLab(size_t channel, double lab_current_A);

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
