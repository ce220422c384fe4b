#include "microsteer/sim/SimulationSettings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace microsteer::sim {

ActuationMatrix_mT_per_A idealPairsActuationMatrix(double per_coil_mT_per_A) {
    ActuationMatrix_mT_per_A m = ActuationMatrix_mT_per_A::Zero();
    for (int axis = 0; axis < 3; ++axis) {
        m(axis, 2 * axis) = per_coil_mT_per_A;
        m(axis, 2 * axis + 1) = per_coil_mT_per_A;
    }
    return m;
}

namespace {

void require(bool ok, const std::string& what) {
    if (!ok) {
        throw std::invalid_argument("simulation settings: " + what);
    }
}

bool isProbability(double p) {
    return std::isfinite(p) && p >= 0.0 && p <= 1.0;
}

}  // namespace

CameraMount SimulationSettings::cameraMount() const {
    const LabVec_um centre =
        imageToLab().toLab(PixelVec{(width_px - 1) / 2.0, (height_px - 1) / 2.0});
    return CameraMount(camera_rotation_deg, camera_mirror, centre);
}

void SimulationSettings::validate() const {
    validateCamera();
    validateRobotAndWorld();
    validateCoils();
}

// The picture: image size, optics, illumination, camera noise and frame timing.
void SimulationSettings::validateCamera() const {
    require(width_px >= 16 && height_px >= 16 && width_px <= 16384 && height_px <= 16384,
            "image size must be between 16 and 16384 px per side");
    require(std::isfinite(um_per_px) && um_per_px > 0.0, "um_per_px must be positive");
    require(std::isfinite(fps) && fps > 0.0 && fps <= 10000.0, "fps must be in (0, 10000]");
    require(std::isfinite(noise_scale) && noise_scale >= 0.0, "noise_scale must be >= 0");
    require(read_noise_DN >= 0.0 && shot_noise_DN_at_background >= 0.0,
            "noise levels must be >= 0");
    require(background_DN > 0.0 && background_DN < 255.0, "background_DN must be in (0, 255)");
    require(vignetting >= 0.0 && vignetting < 1.0, "vignetting must be in [0, 1)");
    require(std::abs(illumination_gradient) < 1.0, "illumination_gradient must be in (-1, 1)");
    require(std::isfinite(defocus_um), "defocus_um must be finite");
    require(std::isfinite(camera_rotation_deg) && std::abs(camera_rotation_deg) <= 360.0,
            "camera_rotation_deg must be in [-360, 360]");
    require(cap_contrast >= 0.0 && cap_contrast < 1.0, "cap_contrast must be in [0, 1)");
    require(std::isfinite(illumination_mottle) && illumination_mottle >= 0.0 &&
                illumination_mottle < 0.5,
            "illumination_mottle must be in [0, 0.5)");
    require(std::isfinite(illumination_mottle_scale_um) && illumination_mottle_scale_um > 0.0,
            "illumination_mottle_scale_um must be positive");
    require(speck_count >= 0 && speck_count <= 100000, "speck_count: 0..100000");
    require(stuck_bead_count >= 0 && stuck_bead_count <= 1000, "stuck_bead_count: 0..1000");
    require(out_of_focus_count >= 0 && out_of_focus_count <= 1000, "out_of_focus_count: 0..1000");
    require(std::isfinite(out_of_focus_max_um) && out_of_focus_max_um >= 3.0 &&
                out_of_focus_max_um <= 100.0,
            "out_of_focus_max_um must be in [3, 100]");
    require(
        std::isfinite(camera_full_well_e) && camera_full_well_e >= 0.0 && camera_full_well_e <= 1e7,
        "camera_full_well_e must be in [0, 1e7] (0: grey-level noise model)");
    require(std::isfinite(camera_read_noise_e) && camera_read_noise_e >= 0.0 &&
                camera_read_noise_e <= 1000.0,
            "camera_read_noise_e must be in [0, 1000]");
    require(camera_bit_depth == 8 || camera_bit_depth == 12, "camera_bit_depth must be 8 or 12");
    require(camera_bit_depth == 8 || color == SimulatedColor::Mono8,
            "camera_bit_depth 12 needs color Mono8 (12-bit frames are grey CV_16U)");
    require(isProbability(drop_frame_probability) && drop_frame_probability < 1.0,
            "drop_frame_probability must be in [0, 1)");
    require(isProbability(late_frame_probability), "late_frame_probability must be in [0, 1]");
    require(late_by.count() >= 0, "late_by must be >= 0");
}

// The robot, the other particles, the fluid and the chamber.
void SimulationSettings::validateRobotAndWorld() const {
    require(std::isfinite(speed_um_s) && speed_um_s >= 0.0, "speed_um_s must be >= 0");
    require(!offset_deg || std::isfinite(*offset_deg), "offset_deg must be finite");
    require(offset_drift_deg_per_min >= 0.0, "offset_drift_deg_per_min must be >= 0");
    require(std::isfinite(offset_steady_drift_deg_per_min), "offset steady drift must be finite");
    require(std::isfinite(intrinsic_turn_rate_deg_s), "intrinsic_turn_rate_deg_s must be finite");
    require(bead_radius_um > 0.1 && bead_radius_um < 50.0, "bead_radius_um must be in (0.1, 50)");
    require(distractor_count >= 0 && distractor_count <= 1000, "distractor_count: 0..1000");
    require(distractor_swimmer_fraction >= 0.0 && distractor_swimmer_fraction <= 1.0,
            "distractor_swimmer_fraction must be in [0, 1]");
    require(debris_count >= 0 && debris_count <= 1000, "debris_count: 0..1000");
    require(
        std::isfinite(chamber_margin_um) && chamber_margin_um >= 0.0 &&
            2.0 * (chamber_margin_um + bead_radius_um) < std::min(width_px, height_px) * um_per_px,
        "chamber_margin_um must be >= 0 and leave room for a bead inside the view");
    require(temperature_C > -20.0 && temperature_C < 100.0, "temperature_C must be in (-20, 100)");
    require(viscosity_mPa_s > 0.0, "viscosity_mPa_s must be positive");
    require(std::isfinite(torque_gain_rad_per_s_mT) && torque_gain_rad_per_s_mT >= 0.0,
            "torque_gain_rad_per_s_mT must be >= 0");
    require(rolling_efficiency >= 0.0 && rolling_efficiency <= 1.0,
            "rolling_efficiency must be in [0, 1]");
    require(
        magnetic_model == MagneticModelKind::Dipole || magnetic_model == MagneticModelKind::Induced,
        "magnetic_model must be dipole or induced");
    require(std::isfinite(cap_nickel_nm) && cap_nickel_nm > 0.0 && cap_nickel_nm < 10000.0,
            "cap_nickel_nm must be in (0, 10000)");
    require(std::isfinite(cap_platinum_nm) && cap_platinum_nm >= 0.0 && cap_platinum_nm < 10000.0,
            "cap_platinum_nm must be in [0, 10000)");
    require(std::isfinite(nickel_saturation_kA_per_m) && nickel_saturation_kA_per_m > 0.0,
            "nickel_saturation_kA_per_m must be positive");
    require(!wall_gap_um || (std::isfinite(*wall_gap_um) && *wall_gap_um > 0.0),
            "wall_gap_um must be positive");
    // Denser than water: a bead that floats has no sedimentation height.
    require(std::isfinite(bead_density_kg_m3) && bead_density_kg_m3 > 1000.0 &&
                bead_density_kg_m3 < 25000.0,
            "bead_density_kg_m3 must be in (1000, 25000)");
}

// The simulation step and the coils.
void SimulationSettings::validateCoils() const {
    require(internal_step_s >= 1e-6 && internal_step_s <= 0.01,
            "internal_step_s must be in [1e-6, 0.01] s");
    require(actuation_mT_per_A.allFinite(), "actuation matrix must be finite");
    require(coil_time_constant_s >= 0.0, "coil_time_constant_s must be >= 0");
    require(actuation_latency_s >= 0.0 && actuation_latency_s < 10.0,
            "actuation_latency_s must be in [0, 10)");
    require(coil_current_limit_A > 0.0, "coil_current_limit_A must be positive");
    require(measured_current_noise_A >= 0.0, "measured_current_noise_A must be >= 0");
}

}  // namespace microsteer::sim
