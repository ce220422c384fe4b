#include "microsteer/amplifier/portable/LabBoardWiring.h"

namespace microsteer {
namespace amplifier {
namespace portable {

LabCoil labCoilFor(size_t channel) {
    switch (channel) {
        case 0:  // +x
            return LabCoil{2, 1};
        case 1:  // -x
            return LabCoil{4, -1};
        case 2:  // +y
            return LabCoil{1, 1};
        case 3:  // -y
            return LabCoil{3, -1};
        case 4:  // +z
            return LabCoil{5, 1};
        case 5:  // -z
            return LabCoil{6, -1};
        default:
            return LabCoil{2, 0};
    }
}

HBridgeDrive labBridgeDriveFor(size_t channel, double current_A, double full_scale_A) {
    const LabCoil coil = labCoilFor(channel);
    return hBridgeDriveFor(coil.duty_sign * current_A, full_scale_A);
}

double channelCurrentFromLab(size_t channel, double lab_current_A) {
    return labCoilFor(channel).duty_sign * lab_current_A;
}

}  // namespace portable
}  // namespace amplifier
}  // namespace microsteer
