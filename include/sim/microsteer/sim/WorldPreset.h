#pragma once
// Named starting points for the simulation settings. `Default` is the clean world every
// figure before issue 15 was made in (six rings on a gently uneven grey field). `Realistic`
// turns on everything a real bright-field bench shows: uneven, mottled illumination, dirt,
// stuck and out-of-focus beads, world debris, and a photon-counting 12-bit camera; its values
// are tuned against real bright-field frames (docs/simulation.md "Realistic frames").

#include <optional>
#include <string_view>

#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

enum class WorldPreset { Default = 1, Realistic };

// Sets the preset's picture knobs in `settings` and leaves every other knob (geometry, seed,
// the robot, physics, coils) as it is. Default resets the picture knobs to their defaults.
void applyWorldPreset(WorldPreset preset, SimulationSettings& settings);

// "default" or "realistic"; nullopt for anything else.
std::optional<WorldPreset> parseWorldPreset(std::string_view name);
std::string_view worldPresetName(WorldPreset preset);

}  // namespace microsteer::sim
