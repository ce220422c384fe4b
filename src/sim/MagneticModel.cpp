#include "microsteer/sim/MagneticModel.h"

#include <cmath>
#include <numbers>

#include "microsteer/core/Angles.h"
#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

namespace {

constexpr double kMu0_T_m_per_A = 1.25663706212e-6;

// Demagnetising factors of a thin cap t0 cos(theta) thick: locally a film, whose field is
// -(M.n) n, averaged over the hemisphere with the thickness as weight. Along the cap's axis
// <n_z^2> = 1/2; across it <n_x^2> = 1/4 (derivation in docs/simulation.md).
constexpr double kDemagEasy = 0.25;
constexpr double kDemagHard = 0.5;

}  // namespace

double InducedCap::easy_saturation_field_mT() const {
    return chi_easy > 0.0 ? kMu0_T_m_per_A * (saturation_moment_A_m2 / volume_m3) / chi_easy * 1e3
                          : 0.0;
}

InducedCap inducedCapFromSettings(const SimulationSettings& s) {
    InducedCap cap;
    const double a_m = s.bead_radius_um * 1e-6;
    cap.volume_m3 = std::numbers::pi * a_m * a_m * s.cap_nickel_nm * 1e-9;
    // The intrinsic susceptibility of Ni (hundreds) is far above 1/N, so the shape sets it.
    cap.chi_easy = 1.0 / kDemagEasy;
    cap.chi_hard = 1.0 / kDemagHard;
    cap.saturation_moment_A_m2 = s.nickel_saturation_kA_per_m * 1e3 * cap.volume_m3;
    return cap;
}

MagneticModel::MagneticModel(const SimulationSettings& s)
    : kind_(s.magnetic_model)
    , dipole_gain_rad_per_s_mT_(s.torque_gain_rad_per_s_mT)
    , bulk_rotational_drag_N_m_s_(8.0 * std::numbers::pi * s.viscosity_mPa_s * 1e-3 *
                                  std::pow(s.bead_radius_um * 1e-6, 3))
    , cap_(inducedCapFromSettings(s)) {}

double MagneticModel::inducedTorqueZ_N_m(const FieldVector_mT& field_mT, double axis_rad,
                                         double tilt_rad) const {
    const double bx = field_mT.x * 1e-3;
    const double by = field_mT.y * 1e-3;
    const double bz = field_mT.z * 1e-3;
    const double ax = std::cos(tilt_rad) * std::cos(axis_rad);
    const double ay = std::cos(tilt_rad) * std::sin(axis_rad);
    const double az = std::sin(tilt_rad);
    // m = V [chi_hard H + (chi_easy - chi_hard)(H.a) a], H = B / mu0.
    const double v_over_mu0 = cap_.volume_m3 / kMu0_T_m_per_A;
    const double along = (cap_.chi_easy - cap_.chi_hard) * (bx * ax + by * ay + bz * az);
    double mx = v_over_mu0 * (cap_.chi_hard * bx + along * ax);
    double my = v_over_mu0 * (cap_.chi_hard * by + along * ay);
    const double mz = v_over_mu0 * (cap_.chi_hard * bz + along * az);
    const double m = std::sqrt(mx * mx + my * my + mz * mz);
    if (m > cap_.saturation_moment_A_m2) {
        // Saturated: the moment cannot grow further; its direction is kept (docs: an upper
        // bound of the torque above saturation).
        const double scale = cap_.saturation_moment_A_m2 / m;
        mx *= scale;
        my *= scale;
    }
    return mx * by - my * bx;
}

MagneticResponse MagneticModel::respond(const FieldVector_mT& field_mT, double heading_rad,
                                        double offset_rad, double yaw_drag_factor) const {
    MagneticResponse r;
    const double b_inplane_mT = std::hypot(field_mT.x, field_mT.y);
    if (b_inplane_mT == 0.0 && field_mT.z == 0.0) {
        return r;
    }
    const double theta_b = std::atan2(field_mT.y, field_mT.x);
    const double axis_rad = heading_rad + offset_rad;  // the moment or the easy axis
    const double misalignment = theta_b - axis_rad;
    // The moment (easy axis) rises out of the plane to the field's elevation: the pitch at
    // which the out-of-plane torque vanishes once the heading has aligned. A fixed moment
    // always lifts its north end toward B_z; an easy axis lifts whichever end is nearer B.
    const double elevation = std::atan2(field_mT.z, b_inplane_mT);
    const bool far_end = kind_ == MagneticModelKind::Induced && std::cos(misalignment) < 0.0;
    r.tilt_rad = far_end ? -elevation : elevation;
    if (kind_ == MagneticModelKind::Dipole) {
        r.yaw_rate_rad_s =
            dipole_gain_rad_per_s_mT_ * b_inplane_mT * std::cos(elevation) * std::sin(misalignment);
    } else {
        r.torque_z_N_m = inducedTorqueZ_N_m(field_mT, axis_rad, r.tilt_rad);
        r.yaw_rate_rad_s = r.torque_z_N_m / (bulk_rotational_drag_N_m_s_ * yaw_drag_factor);
    }
    if (r.tilt_rad != 0.0) {
        // The propulsion axis sits at -alpha from the moment; the pitch turns it about the
        // in-plane axis perpendicular to the moment, so its in-plane part shrinks and turns.
        const double along = std::cos(offset_rad) * std::cos(r.tilt_rad);
        const double across = std::sin(offset_rad);
        r.speed_factor = std::hypot(along, across);
        r.propulsion_turn_rad = wrapAngle_rad(offset_rad + std::atan2(-across, along));
    }
    return r;
}

}  // namespace microsteer::sim
