#pragma once
// Independent random streams from one user seed (SplitMix64 finaliser), so that adding a
// draw in one part of the simulation does not shift every other part's numbers.

#include <cstdint>

namespace microsteer::sim {

enum class SeedStream : std::uint64_t { World = 1, Noise, Camera, Coils, StaticScene };

inline std::uint64_t deriveSeed(std::uint64_t seed, SeedStream stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(stream) + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

}  // namespace microsteer::sim
