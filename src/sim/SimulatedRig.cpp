#include "microsteer/sim/SimulatedRig.h"

namespace microsteer::sim {

SimulatedRig makeSimulatedRig(const SimulationSettings& settings) {
    SimulatedRig rig;
    rig.world = std::make_shared<World>(settings);
    rig.camera = std::make_unique<SimulatedMicroscope>(rig.world, settings);
    rig.coils = std::make_unique<SimulatedCoils>(rig.world, settings);
    return rig;
}

}  // namespace microsteer::sim
