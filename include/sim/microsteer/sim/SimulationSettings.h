#pragma once
// Every knob of the simulated world, its microscope and its coils, with its default.
// docs/simulation.md gives the source or the reasoning behind each default.

#include <chrono>
#include <cstdint>
#include <optional>

#include "microsteer/core/Coils.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/core/Vec2.h"
#include "microsteer/sim/CameraMount.h"
#include "microsteer/sim/MagneticModel.h"

namespace microsteer::sim {

enum class SimulatedColor : std::uint8_t {
    Mono8 = 1,  // CV_8UC1, what the bright-field cameras of the set-up deliver
    Bgr8,       // CV_8UC3, the same grey image in three channels (for colour-camera paths)
};

// Ideal pairs: each coil adds `per_coil_mT_per_A` along its pair's axis (+x,-x,+y,-y,+z,-z
// channel order), so equal currents in both coils of a pair add up.
ActuationMatrix_mT_per_A idealPairsActuationMatrix(double per_coil_mT_per_A = 0.5);

struct SimulationSettings {
    // ---- camera -----------------------------------------------------------------------
    int width_px{1280};
    int height_px{1024};
    double um_per_px{0.345};  // 3.45 um pixels behind a 10x objective
    double fps{30.0};
    SimulatedColor color{SimulatedColor::Mono8};
    double noise_scale{1.0};                  // multiplies shot and read noise; 0 = noise-free
    double read_noise_DN{1.0};                // camera read noise, grey levels (8-bit) rms
    double shot_noise_DN_at_background{1.8};  // photon noise rms at the mean background level
    double background_DN{160.0};              // mean illumination in grey levels
    double vignetting{0.12};                  // relative brightness lost in the image corners
    double illumination_gradient{0.06};       // relative left-to-right brightness ramp
    double defocus_um{0.0};     // |z| distance from focus: wider edges, weaker contrast
    double cap_contrast{0.18};  // extra darkening of the Janus cap half; 0 = symmetric
    // ---- realism of the picture (docs/simulation.md "Realistic frames"; all off by default,
    // the `realistic` world preset turns them on) ------------------------------------------
    // Smooth illumination non-uniformity beyond the vignetting (dust and defects on the
    // condenser, uneven lamp): relative rms of a random field of this correlation length.
    double illumination_mottle{0.0};
    double illumination_mottle_scale_um{40.0};
    int speck_count{0};                // tiny static specks in the image (dirt on the glass)
    int stuck_bead_count{0};           // beads stuck to the coverslip: in focus, never move
    int out_of_focus_count{0};         // beads above the focal plane: blurred, larger, fainter
    double out_of_focus_max_um{15.0};  // their depths are uniform in [3 um, this]
    // Camera as a photon counter: 0 keeps the grey-level noise model above. Otherwise the
    // signal is full_well_e * DN / 255 electrons with Poisson shot noise, read noise in
    // electrons, and the gain full_well_e / (2^bits - 1) e-/ADU (noise_scale still scales).
    double camera_full_well_e{0.0};
    double camera_read_noise_e{0.0};
    // 8: CV_8U frames. 12: values 0..4095 in CV_16U frames, as many scientific cameras send.
    int camera_bit_depth{8};
    // Realtime: grab() paces frames at fps on the steady clock (the GUI). Otherwise frames
    // come as fast as the CPU allows (tests, trials, benchmarks).
    bool realtime{false};
    // How the camera is mounted against the coil axes (sim/CameraMount.h): the image turned
    // counter-clockwise by camera_rotation_deg about the centre of the view and, when
    // camera_mirror is set, mirrored. The world (field, positions, headings) stays in the
    // coil axes; the frame that undoes the mount is coils.camera_rotation_deg/camera_mirror
    // with the same two values (what calibrate-frame finds).
    double camera_rotation_deg{0.0};
    bool camera_mirror{false};

    // ---- faults of the camera ----------------------------------------------------------
    double drop_frame_probability{0.0};  // a frame is lost: its sequence number is skipped
    double late_frame_probability{0.0};  // a frame arrives `late_by` after its exposure
    std::chrono::milliseconds late_by{50};

    // ---- the robot (particle id 0) ------------------------------------------------------
    double speed_um_s{8.0};
    // Angle of the magnetic moment relative to the propulsion heading. Unset: drawn uniform
    // in (-180, 180] from the seed. Hidden from the controller; only ground truth has it.
    std::optional<double> offset_deg;
    // RMS change of the offset after one minute, as a random walk (grows with sqrt(t)).
    double offset_drift_deg_per_min{0.0};
    // A deterministic trend of the offset (e.g. a slowly magnetised cap), added to the walk.
    double offset_steady_drift_deg_per_min{0.0};
    double intrinsic_turn_rate_deg_s{6.0};  // omega0: curved paths without field
    // Default: centre of the view. In the world's (coil) axes, which are the image's unless
    // the camera is turned or mirrored.
    std::optional<LabVec_um> start_position_um;
    double start_heading_deg{0.0};  // lab frame, counter-clockwise from +x
    double bead_radius_um{2.35};    // 4.7 um Janus beads

    // ---- other particles ----------------------------------------------------------------
    int distractor_count{6};                  // passive beads and other swimmers
    double distractor_swimmer_fraction{0.5};  // share of the distractors that swim
    int debris_count{0};                      // static, smaller, different look

    // ---- the chamber --------------------------------------------------------------------
    // Walls no particle crosses, as the sides of a real channel: a rectangle inside the field
    // of view, `chamber_margin_um` in from each edge of the image. Off: an open sample that
    // swimmers leave (the desktop app turns the walls on for new sessions).
    bool chamber_walls{false};
    double chamber_margin_um{10.0};

    // ---- physics ------------------------------------------------------------------------
    double temperature_C{25.0};
    double viscosity_mPa_s{0.890};  // water at 25 C
    // Magnetic torque gain: dphi/dt = k |B| sin(theta_B - phi - alpha). 6 rad/(s mT) turns a
    // 90 deg misalignment to within 6 deg in 0.5 s at 1 mT.
    double torque_gain_rad_per_s_mT{6.0};
    // ---- magnetism (docs/simulation.md, "Magnetic models") -----------------------------
    // Dipole: the fixed moment above. Induced: the paramagnetic Ni cap of the paper's beads
    // (15 nm Ni under 40 nm Pt), torque ~ B^2 sin 2(theta_B - phi - alpha).
    MagneticModelKind magnetic_model{MagneticModelKind::Dipole};
    double cap_nickel_nm{15.0};                // at the cap's pole; t0 cos(theta) towards its rim
    double cap_platinum_nm{40.0};              // non-magnetic; counts for the bead's weight
    double nickel_saturation_kA_per_m{485.0};  // M_s of Ni at room temperature (Kittel)
    // ---- the coverslip (docs/simulation.md, "Near the wall") ---------------------------
    // On: drag and diffusion of every bead corrected for its gap above the wall.
    bool near_wall{true};
    // The gap between bead and wall. Unset: each bead's sedimentation length kT / (m_b g).
    std::optional<double> wall_gap_um;
    double bead_density_kg_m3{1050.0};  // polystyrene

    double internal_step_s{0.5e-3};  // Euler-Maruyama step, independent of the frame rate
    bool brownian{true};             // thermal noise on (tests of pure kinematics turn it off)
    // Rolling on the glass (MagneticRoller): translation per (radius x rotation rate about an
    // axis in the plane); 1 would be rolling without slip. docs/simulation.md, "Rolling".
    double rolling_efficiency{0.2};

    // ---- coils --------------------------------------------------------------------------
    ActuationMatrix_mT_per_A actuation_mT_per_A{idealPairsActuationMatrix()};
    double coil_time_constant_s{5e-3};      // first-order lag of the field behind the currents
    double actuation_latency_s{0.0};        // currents take effect this much simulated time later
    double coil_current_limit_A{5.0};       // apply() refuses larger magnitudes
    double measured_current_noise_A{1e-3};  // rms noise on status().measured_A
    // Fault: the simulated amplifier reports overcurrent (and safe-stops) once simulated time
    // reaches this.
    std::optional<double> overcurrent_fault_at_s;

    std::uint64_t seed{1};

    // The conversion every part must use for this image geometry.
    ImageToLab imageToLab() const { return ImageToLab(um_per_px, height_px); }
    // The camera's mount about the centre of the view (identity by default).
    CameraMount cameraMount() const;
    // Throws std::invalid_argument naming the first bad knob (start-up only).
    void validate() const;

  private:
    // The parts of validate(), in its order (so the same knob is named first).
    void validateCamera() const;
    void validateRobotAndWorld() const;
    void validateCoils() const;
};

}  // namespace microsteer::sim
