#pragma once
// How the coils' field turns a Janus swimmer: the torque about the wall normal (its heading)
// and, when the field has a component out of the plane, the tilt of the moment and what the
// tilt does to the in-plane propulsion. Two models (SimulationSettings::magnetic_model):
//   Dipole:  a fixed moment at heading + alpha; yaw rate k |B_xy| cos(tilt) sin(theta_B - phi -
//            alpha), one stable heading (the simulator as it always was when B_z = 0).
//   Induced: a paramagnetic Ni cap whose shape makes one axis (at heading + alpha) easier to
//            magnetise than the others; the moment is induced along it, the torque goes as
//            B^2 sin 2(theta_B - phi - alpha): two stable headings, and reversing the field
//            does not reverse the swimmer. The moment saturates at the Ni saturation moment.
// docs/simulation.md ("Magnetic models") derives every number and gives the sources.

#include <cstdint>

#include "microsteer/core/Coils.h"

namespace microsteer::sim {

struct SimulationSettings;

enum class MagneticModelKind : std::uint8_t { Dipole = 1, Induced };

// The induced model's cap, from the settings: a line-of-sight evaporated Ni film, t0 cos(theta)
// thick over a hemisphere (theta from the cap's pole).
struct InducedCap {
    double volume_m3{0.0};               // pi a^2 t0: the Ni in the cap
    double chi_easy{0.0};                // effective susceptibility along the easy axis (1/N)
    double chi_hard{0.0};                // and across it
    double saturation_moment_A_m2{0.0};  // M_s * volume
    // The field that saturates the cap along its easy axis: mu0 N_easy M_s.
    double easy_saturation_field_mT() const;
};
InducedCap inducedCapFromSettings(const SimulationSettings& s);

struct MagneticResponse {
    double yaw_rate_rad_s{0.0};  // of the body: d(heading)/dt from the field
    double torque_z_N_m{0.0};    // the torque about the wall normal (induced model; 0 for dipole)
    // Signed tilt of the moment (or easy) axis out of the plane; positive lifts the axis end
    // that the field pulls toward +z.
    double tilt_rad{0.0};
    // The in-plane direction of propulsion minus the untilted heading, and the in-plane
    // speed over v0: a tilted swimmer propels partly out of the plane.
    double propulsion_turn_rad{0.0};
    double speed_factor{1.0};
};

class MagneticModel {
  public:
    explicit MagneticModel(const SimulationSettings& s);

    // heading_rad: the body's heading phi (the propulsion direction when untilted);
    // offset_rad: alpha, the moment (easy axis) relative to it; yaw_drag_factor: the
    // rotational drag about the wall normal relative to the bulk (NearWall.h).
    MagneticResponse respond(const FieldVector_mT& field_mT, double heading_rad, double offset_rad,
                             double yaw_drag_factor) const;

    MagneticModelKind kind() const { return kind_; }
    const InducedCap& cap() const { return cap_; }

  private:
    double inducedTorqueZ_N_m(const FieldVector_mT& field_mT, double axis_rad,
                              double tilt_rad) const;

    MagneticModelKind kind_;
    double dipole_gain_rad_per_s_mT_;
    double bulk_rotational_drag_N_m_s_;  // 8 pi eta a^3
    InducedCap cap_;
};

}  // namespace microsteer::sim
