#pragma once
// How the camera turns the light at a pixel (in 8-bit grey levels of the illumination, DN)
// into its output value and noise: either the grey-level model (shot and read noise given in
// DN) or a photon counter (electrons, Poisson shot noise, read noise in electrons, a gain in
// e-/ADU), with 8- or 12-bit output. docs/simulation.md "The camera as a photon counter".

#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

struct CameraResponse {
    int bit_depth{8};
    float max_value{255.0f};      // 2^bits - 1
    float output_per_DN{1.0f};    // output value per grey level of the light
    float variance_per_DN{0.0f};  // noise variance (output units^2) per grey level: shot
    float variance_floor{0.0f};   // noise variance (output units^2) at no light: read
    double gain_e_per_ADU{0.0};   // photon-counter model only, else 0
};

CameraResponse cameraResponse(const SimulationSettings& settings);

}  // namespace microsteer::sim
