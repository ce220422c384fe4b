#pragma once
// Everything in the picture that does not move, multiplied once into the illumination image
// the renderer copies every frame (so it costs nothing per frame): a smooth mottle of the
// illumination, tiny specks of dirt, beads stuck to the coverslip and beads out of focus above
// it. None of them is part of the World: they are not in the ground truth and the swimmers do
// not collide with them (a stuck bead the robot crosses is drawn over, as a bead at another
// depth would be). Drawn from the seed's own stream: the same seed, the same sample.

#include <cstdint>

#include "microsteer/sim/BeadProfile.h"
#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

// `illumination` holds the bead-free image in grey levels; multiplies the static scene of
// `settings` into it (nothing when every count and the mottle are zero).
void applyStaticScene(const SimulationSettings& settings, std::uint64_t seed,
                      FloatImageView illumination);

}  // namespace microsteer::sim
