#pragma once
// The one table of every setting: its JSON key, the field it fills and, for every number, the
// physical range it must lie in. The JSON reader and writer (SettingsJson), the range check
// (SettingsRanges) and the table in docs/settings.md are all made from these lists, so they
// cannot disagree.
//
// A visitor V is called as v(key, field) for enums, flags and text, and as
// v(key, field, SettingRange) for every number (also inside std::optional, vectors and
// current arrays: the range applies to each component). visitSettings() also calls
// v.section(name) before each section's fields.

#include <optional>
#include <string_view>

#include "microsteer/coils/CurrentLimits.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

// The settings file format this build reads and writes.
inline constexpr int kSettingsVersion = 1;

// Closed range [min, max] in `unit`; `also`, when set, is one more accepted value outside the
// range with a meaning of its own (0 for "the source's own frame rate").
struct SettingRange {
    double min;
    double max;
    std::string_view unit;
    std::optional<double> also{};
    std::string_view also_means{};

    bool contains(double v) const { return (v >= min && v <= max) || (also && v == *also); }
};

template <class V, class S>
void sourceFields(V& v, S& s) {
    v("spec", s.spec);
    // From a 100x oil objective on a small-pixel sensor to a macro lens.
    v("um_per_px", s.um_per_px, SettingRange{0.01, 100.0, "um/px"});
    v("fps", s.fps, SettingRange{0.1, 10000.0, "fps", 0.0, "the source's own"});
    v("play_at_frame_rate", s.play_at_frame_rate);
    // null: leave the camera's own value.
    v("genicam_exposure_us", s.genicam.exposure_us, SettingRange{1.0, 1e7, "us"});
    v("genicam_gain_dB", s.genicam.gain_dB, SettingRange{-20.0, 60.0, "dB"});
    v("genicam_frame_rate_fps", s.genicam.frame_rate_fps, SettingRange{0.1, 10000.0, "fps"});
    v("genicam_roi_px", s.genicam.roi, SettingRange{0.0, 65535.0, "px"});
    v("genicam_binning", s.genicam.binning, SettingRange{1.0, 16.0, "x"});
    v("genicam_pixel_format", s.genicam.pixel_format);
}

template <class V, class S>
void simulationFields(V& v, S& s) {
    v("width_px", s.width_px, SettingRange{16.0, 16384.0, "px"});
    v("height_px", s.height_px, SettingRange{16.0, 16384.0, "px"});
    v("um_per_px", s.um_per_px, SettingRange{0.01, 100.0, "um/px"});
    v("fps", s.fps, SettingRange{0.1, 10000.0, "fps"});
    v("color", s.color);
    v("noise_scale", s.noise_scale, SettingRange{0.0, 100.0, ""});
    v("read_noise_DN", s.read_noise_DN, SettingRange{0.0, 100.0, "DN"});
    v("shot_noise_DN_at_background", s.shot_noise_DN_at_background, SettingRange{0.0, 100.0, "DN"});
    v("background_DN", s.background_DN, SettingRange{1.0, 254.0, "DN"});
    v("vignetting", s.vignetting, SettingRange{0.0, 0.99, ""});
    v("illumination_gradient", s.illumination_gradient, SettingRange{-0.99, 0.99, ""});
    // Contrast halves at 3 um; at 50 um a bead has faded into the background.
    v("defocus_um", s.defocus_um, SettingRange{-50.0, 50.0, "um"});
    v("cap_contrast", s.cap_contrast, SettingRange{0.0, 0.99, ""});
    v("realtime", s.realtime);
    // The realism of the picture (issue 15; off unless the `realistic` world preset is used).
    v("illumination_mottle", s.illumination_mottle, SettingRange{0.0, 0.49, ""});
    v("illumination_mottle_scale_um", s.illumination_mottle_scale_um,
      SettingRange{0.1, 100000.0, "um"});
    v("speck_count", s.speck_count, SettingRange{0.0, 100000.0, ""});
    v("stuck_bead_count", s.stuck_bead_count, SettingRange{0.0, 1000.0, ""});
    v("out_of_focus_count", s.out_of_focus_count, SettingRange{0.0, 1000.0, ""});
    v("out_of_focus_max_um", s.out_of_focus_max_um, SettingRange{3.0, 100.0, "um"});
    // 0: the grey-level noise model (read_noise_DN, shot_noise_DN_at_background).
    v("camera_full_well_e", s.camera_full_well_e, SettingRange{0.0, 1e7, "e-"});
    v("camera_read_noise_e", s.camera_read_noise_e, SettingRange{0.0, 1000.0, "e-"});
    // 8 (CV_8U) or 12 (0..4095 in CV_16U).
    v("camera_bit_depth", s.camera_bit_depth, SettingRange{8.0, 12.0, "bit"});
    v("drop_frame_probability", s.drop_frame_probability, SettingRange{0.0, 0.99, ""});
    v("late_frame_probability", s.late_frame_probability, SettingRange{0.0, 1.0, ""});
    v("late_by_ms", s.late_by, SettingRange{0.0, 10000.0, "ms"});
    v("speed_um_s", s.speed_um_s, SettingRange{0.0, 1000.0, "um/s"});
    v("offset_deg", s.offset_deg, SettingRange{-180.0, 180.0, "deg"});
    v("offset_drift_deg_per_min", s.offset_drift_deg_per_min, SettingRange{0.0, 3600.0, "deg/min"});
    v("offset_steady_drift_deg_per_min", s.offset_steady_drift_deg_per_min,
      SettingRange{-3600.0, 3600.0, "deg/min"});
    v("intrinsic_turn_rate_deg_s", s.intrinsic_turn_rate_deg_s,
      SettingRange{-720.0, 720.0, "deg/s"});
    // Inside the view as well (checked with the image size).
    v("start_position_um", s.start_position_um, SettingRange{0.0, 1.6384e6, "um"});
    v("start_heading_deg", s.start_heading_deg, SettingRange{-360.0, 360.0, "deg"});
    v("bead_radius_um", s.bead_radius_um, SettingRange{0.1, 50.0, "um"});
    v("distractor_count", s.distractor_count, SettingRange{0.0, 1000.0, ""});
    v("distractor_swimmer_fraction", s.distractor_swimmer_fraction, SettingRange{0.0, 1.0, ""});
    v("debris_count", s.debris_count, SettingRange{0.0, 1000.0, ""});
    // The chamber's walls (sim::World; the app turns them on for new sessions).
    v("chamber_walls", s.chamber_walls);
    v("chamber_margin_um", s.chamber_margin_um, SettingRange{0.0, 100000.0, "um"});
    v("temperature_C", s.temperature_C, SettingRange{0.0, 100.0, "C"});
    // From water near boiling (0.28) to glycerol (1400).
    v("viscosity_mPa_s", s.viscosity_mPa_s, SettingRange{0.2, 2000.0, "mPa s"});
    v("torque_gain_rad_per_s_mT", s.torque_gain_rad_per_s_mT,
      SettingRange{0.0, 1000.0, "rad/(s mT)"});
    // The magnetic model and the cap (docs/simulation.md, "Magnetic models").
    v("magnetic_model", s.magnetic_model);
    v("cap_nickel_nm", s.cap_nickel_nm, SettingRange{0.1, 1000.0, "nm"});
    v("cap_platinum_nm", s.cap_platinum_nm, SettingRange{0.0, 1000.0, "nm"});
    v("nickel_saturation_kA_per_m", s.nickel_saturation_kA_per_m,
      SettingRange{1.0, 2000.0, "kA/m"});
    // The coverslip (docs/simulation.md, "Near the wall"); null gap: the sedimentation length.
    v("near_wall", s.near_wall);
    v("wall_gap_um", s.wall_gap_um, SettingRange{0.001, 1000.0, "um"});
    v("bead_density_kg_m3", s.bead_density_kg_m3, SettingRange{1001.0, 24000.0, "kg/m3"});
    // At most kMaxSimulationStepsPerFrame steps per frame as well (with simulation.fps).
    v("internal_step_s", s.internal_step_s, SettingRange{1e-6, 0.01, "s"});
    v("brownian", s.brownian);
    // Translation / (radius x rotation rate) of a bead rolling on the glass; 1 = no slip.
    v("rolling_efficiency", s.rolling_efficiency, SettingRange{0.0, 1.0, ""});
    v("coil_time_constant_s", s.coil_time_constant_s, SettingRange{0.0, 10.0, "s"});
    v("actuation_latency_s", s.actuation_latency_s, SettingRange{0.0, 5.0, "s"});
    v("coil_current_limit_A", s.coil_current_limit_A, SettingRange{0.001, 100.0, "A"});
    v("measured_current_noise_A", s.measured_current_noise_A, SettingRange{0.0, 1.0, "A"});
    v("overcurrent_fault_at_s", s.overcurrent_fault_at_s, SettingRange{0.0, 1e6, "s"});
    v("seed", s.seed, SettingRange{0.0, 18446744073709551615.0, ""});
    // The camera turned and mirrored against the coil axes (sim/CameraMount.h).
    v("camera_rotation_deg", s.camera_rotation_deg, SettingRange{-360.0, 360.0, "deg"});
    v("camera_mirror", s.camera_mirror);
}

template <class V, class S>
void detectorFields(V& v, S& s) {
    v("polarity", s.polarity);
    v("channel", s.channel);
    v("refinement", s.refinement);
    // From a bacterium-sized bead to a 0.2 mm robot; in pixels within
    // [kMinDetectorDiameter_px, kMaxDetectorDiameter_px] as well (with the source's um/px).
    v("diameter_um", s.diameter_um, SettingRange{0.5, 200.0, "um"});
    v("diameter_px", s.diameter_px, SettingRange{2.0, 200.0, "px"});
    v("min_diameter_um", s.min_diameter_um, SettingRange{0.1, 400.0, "um"});
    v("max_diameter_um", s.max_diameter_um, SettingRange{0.1, 400.0, "um"});
    v("max_eccentricity", s.max_eccentricity, SettingRange{0.0, 1.0, ""});
    v("min_separation_px", s.min_separation_px, SettingRange{0.0, 1000.0, "px"});
    v("background_scale_px", s.background_scale_px, SettingRange{8.0, 4096.0, "px"});
    // Up to the full scale of 16-bit data.
    v("threshold", s.threshold, SettingRange{0.0, 65535.0, "DN"});
    v("threshold_sigma", s.threshold_sigma, SettingRange{0.5, 100.0, "sigma"});
    v("min_threshold_steps", s.min_threshold_steps, SettingRange{0.0, 1000.0, "steps"});
    v("min_mass", s.min_mass, SettingRange{0.0, 1e12, "DN px"});
    v("downsample", s.downsample, SettingRange{0.0, 16.0, "x", 0.0, "automatic"});
    v("radial_inner_fraction", s.radial_inner_fraction, SettingRange{0.0, 0.95, ""});
    v("radial_outer_fraction", s.radial_outer_fraction, SettingRange{0.1, 2.0, ""});
}

template <class V, class S>
void trackingFields(V& v, S& s) {
    v("select_radius_um", s.select_radius_um, SettingRange{0.0, 10000.0, "um"});
    v("max_coast_s", s.max_coast_s, SettingRange{0.0, 60.0, "s"});
    v("full_detection_interval_s", s.full_detection_interval_s, SettingRange{0.0, 60.0, "s"});
    v("max_speed_um_s", s.max_speed_um_s, SettingRange{0.1, 1000.0, "um/s"});
    // Between 2 and 40 robot diameters as well (checked with detector.diameter_um).
    v("roi_size_um", s.roi_size_um, SettingRange{1.0, 8000.0, "um"});
    v("detector_origin", s.detector_origin);
    v("detector_source", s.detector_source);
}

template <class V, class S>
void controlFields(V& v, S& s) {
    constexpr double kPi = 3.14159265358979323846;
    v("mode", s.mode);
    // Lab electromagnets give a few mT; 50 mT is a large permanent-magnet system.
    v("field_magnitude_mT", s.field_magnitude_mT, SettingRange{0.0, 50.0, "mT"});
    v("paper_window_n", s.paper_window_n, SettingRange{2.0, 1000.0, "frames"});
    v("velocity_window_s", s.velocity_window_s, SettingRange{0.01, 60.0, "s"});
    v("adaptive_n", s.adaptive_n);
    v("target_heading_snr", s.target_heading_snr, SettingRange{0.1, 1000.0, ""});
    v("adaptive_window_min_s", s.adaptive_window_min_s, SettingRange{0.0, 10.0, "s"});
    v("adaptive_window_max_s", s.adaptive_window_max_s, SettingRange{0.01, 10.0, "s"});
    v("velocity_noise_model", s.velocity_noise_model);
    v("offset_window_s", s.offset_window_s, SettingRange{0.1, 600.0, "s"});
    v("field_settle_s", s.field_settle_s, SettingRange{0.0, 60.0, "s"});
    v("field_change_threshold_rad", s.field_change_threshold_rad, SettingRange{0.0, kPi, "rad"});
    v("outlier_threshold_rad", s.outlier_threshold_rad, SettingRange{0.0, kPi, "rad"});
    v("min_speed_um_s", s.min_speed_um_s, SettingRange{0.0, 1000.0, "um/s"});
    v("min_sample_snr", s.min_sample_snr, SettingRange{0.0, 1000.0, ""});
    v("arrival_threshold_um", s.arrival_threshold_um, SettingRange{0.1, 10000.0, "um"});
    v("node_spacing_um", s.node_spacing_um, SettingRange{0.5, 1000.0, "um"});
    v("path_smoothing_um", s.path_smoothing_um, SettingRange{0.0, 1000.0, "um"});
    v("path_following", s.path_following);
    v("lookahead_um", s.lookahead_um, SettingRange{0.1, 1000.0, "um"});
    v("end_of_path", s.end_of_path);
    v("planner_enabled", s.planner_enabled);
    v("obstacle_margin_um", s.obstacle_margin_um, SettingRange{0.0, 1000.0, "um"});
    v("robot_radius_um", s.robot_radius_um, SettingRange{0.1, 500.0, "um"});
    v("planner_cell_um", s.planner_cell_um, SettingRange{0.1, 100.0, "um"});
    v("planner_border_um", s.planner_border_um, SettingRange{0.0, 1000.0, "um"});
    v("replan_min_interval_s", s.replan_min_interval_s, SettingRange{0.0, 60.0, "s"});
    v("hold_release_um", s.hold_release_um, SettingRange{0.0, 10000.0, "um"});
    v("expected_latency_s", s.expected_latency_s, SettingRange{0.0, 1.0, "s"});
    v("max_track_gap_s", s.max_track_gap_s, SettingRange{0.01, 60.0, "s"});
    // Stops a run whose robot turns against the field (a mirror the frame does not know).
    v("handedness_check", s.handedness_check);
    // An induced moment: the offset modulo 180 deg (docs/control.md, "Induced moments").
    v("axial_offset", s.axial_offset);
    v("axial_max_turn_rad", s.axial_max_turn_rad, SettingRange{0.05, 1.5, "rad"});
}

template <class V, class S>
void coilFields(V& v, S& s) {
    v("spec", s.spec);
    v("protocol", s.protocol);
    v("baud", s.baud, SettingRange{300.0, 10'000'000.0, "baud", 0.0, "the protocol's default"});
    v("calibration_file", s.calibration_file);
    // The upper end is the documented cap every amplifier link enforces (docs/coils.md).
    v("max_abs_A", s.limits.max_abs_A,
      SettingRange{0.001, coils::CurrentLimits::kMaxAbsCap_A, "A"});
    v("max_slew_A_per_s", s.limits.max_slew_A_per_s, SettingRange{0.01, 100000.0, "A/s"});
    v("camera_rotation_deg", s.camera_rotation_deg, SettingRange{-360.0, 360.0, "deg"});
    v("camera_mirror", s.camera_mirror);
    // SerialTransfer's duty full scale; positive and finite (the calibration's wins).
    v("full_scale_A", s.full_scale_A, SettingRange{0.001, 1000.0, "A"});
}

template <class V, class S>
void loopFields(V& v, S& s) {
    v("realtime_priority", s.realtime_priority);
    // The capture thread gets one less, an amplifier's I/O thread one more.
    v("loop_priority", s.loop_priority, SettingRange{2.0, 98.0, ""});
}

template <class V, class S>
void fieldModeFields(V& v, S& s) {
    v("mode", s.mode);
    v("manual_direction_deg", s.manual_direction_deg, SettingRange{-360.0, 360.0, "deg"});
    // The coil limits apply on top (a larger request is scaled down, its direction kept).
    v("manual_magnitude_mT", s.manual_magnitude_mT, SettingRange{0.0, 50.0, "mT"});
    v("manual_z_mT", s.manual_z_mT, SettingRange{-50.0, 50.0, "mT"});
    v("rolling_amplitude_mT", s.rolling_amplitude_mT, SettingRange{0.0, 50.0, "mT"});
    // Below half the frame rate as well (the loop renders the field once per frame).
    v("rolling_frequency_Hz", s.rolling_frequency_Hz, SettingRange{0.0, 1000.0, "Hz"});
    v("rolling_alpha_deg", s.rolling_alpha_deg, SettingRange{-360.0, 360.0, "deg"});
    v("rolling_gamma_deg", s.rolling_gamma_deg, SettingRange{0.0, 180.0, "deg"});
    v("rolling_psi_deg", s.rolling_psi_deg, SettingRange{0.0, 90.0, "deg"});
    v("rolling_turn_rate_deg_s", s.rolling_turn_rate_deg_s, SettingRange{1.0, 36000.0, "deg/s"});
    v("rolling_amplitude_rate_mT_s", s.rolling_amplitude_rate_mT_s,
      SettingRange{0.01, 10000.0, "mT/s"});
    v("script_file", s.script_file);
}

// Every section in file order, with v.section(name) before its fields.
template <class V, class P>
void visitSettings(V& v, P& s) {
    v.section("source");
    sourceFields(v, s.source);
    v.section("simulation");
    simulationFields(v, s.simulation);
    v.section("detector");
    detectorFields(v, s.tracking.detector);
    v.section("tracking");
    trackingFields(v, s.tracking);
    v.section("control");
    controlFields(v, s.control);
    v.section("coils");
    coilFields(v, s.coils);
    v.section("loop");
    loopFields(v, s.loop);
    v.section("field");
    fieldModeFields(v, s.field);
}

}  // namespace microsteer::pipeline
