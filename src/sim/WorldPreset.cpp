#include "microsteer/sim/WorldPreset.h"

namespace microsteer::sim {

namespace {

// The picture knobs of a default SimulationSettings, so Default undoes Realistic.
void applyDefaultPicture(SimulationSettings& s) {
    const SimulationSettings d;
    s.read_noise_DN = d.read_noise_DN;
    s.shot_noise_DN_at_background = d.shot_noise_DN_at_background;
    s.background_DN = d.background_DN;
    s.vignetting = d.vignetting;
    s.illumination_gradient = d.illumination_gradient;
    s.illumination_mottle = d.illumination_mottle;
    s.illumination_mottle_scale_um = d.illumination_mottle_scale_um;
    s.speck_count = d.speck_count;
    s.stuck_bead_count = d.stuck_bead_count;
    s.out_of_focus_count = d.out_of_focus_count;
    s.out_of_focus_max_um = d.out_of_focus_max_um;
    s.debris_count = d.debris_count;
    s.camera_full_well_e = d.camera_full_well_e;
    s.camera_read_noise_e = d.camera_read_noise_e;
    s.camera_bit_depth = d.camera_bit_depth;
}

}  // namespace

void applyWorldPreset(WorldPreset preset, SimulationSettings& s) {
    applyDefaultPicture(s);
    if (preset != WorldPreset::Realistic) {
        return;
    }
    // Why each value: docs/simulation.md "Realistic frames" (measured against the real
    // bright-field frames there).
    s.vignetting = 0.15;
    s.illumination_gradient = 0.06;
    s.illumination_mottle = 0.009;
    s.illumination_mottle_scale_um = 16.0;
    s.speck_count = 40;
    s.stuck_bead_count = 3;
    s.out_of_focus_count = 4;
    s.out_of_focus_max_um = 15.0;
    s.debris_count = 6;
    s.camera_full_well_e = 7500.0;
    s.camera_read_noise_e = 5.0;
    s.camera_bit_depth = 12;
}

std::optional<WorldPreset> parseWorldPreset(std::string_view name) {
    if (name == "default") {
        return WorldPreset::Default;
    }
    if (name == "realistic") {
        return WorldPreset::Realistic;
    }
    return std::nullopt;
}

std::string_view worldPresetName(WorldPreset preset) {
    return preset == WorldPreset::Realistic ? "realistic" : "default";
}

}  // namespace microsteer::sim
