#pragma once
// A magnetic bead resting on the glass: its moment turns towards the field in three
// dimensions, and whatever part of that rotation is about an axis in the plane makes it roll
// on the glass like a wheel (with slip). A field rotating about an axis in the plane rolls
// the bead perpendicular to that axis, at a speed that grows with the frequency until the
// magnetic torque can no longer keep up with the rotational drag (step-out); a field
// spinning about the vertical turns the bead in place. docs/simulation.md, "Rolling".
//
// Only the rolling displacement is modelled here; the swimmer's own heading and propulsion
// stay in World. With a field in the plane the moment stays in the plane, its rotation is
// about z, and the roller adds nothing.

#include <Eigen/Core>

#include "microsteer/core/Coils.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::sim {

class MagneticRoller {
  public:
    MagneticRoller() = default;
    // `torque_gain_rad_per_s_mT`: m / ζ_r, the same k as the swimmer's in-plane turning.
    // `rolling_efficiency`: translation / (radius × rotation rate about an in-plane axis).
    MagneticRoller(double moment_angle_rad, double radius_um, double torque_gain_rad_per_s_mT,
                   double rolling_efficiency);

    // One step of h_s in the field b: ζ_r Ω = m × B turns the moment (exactly, as a rotation
    // by |Ω| h), and the bead rolls by ε a (Ω × z) h. Returns that displacement.
    LabVec_um step(const FieldVector_mT& b_mT, double h_s);

    // The moment back in the plane at this angle (a reset robot).
    void setMomentInPlane(double moment_angle_rad);

    // Unit moment direction and the bead's magnetic angular velocity in field b.
    const Eigen::Vector3d& moment() const { return moment_; }
    Eigen::Vector3d angularVelocity_rad_s(const FieldVector_mT& b_mT) const;

  private:
    Eigen::Vector3d moment_{1.0, 0.0, 0.0};
    double radius_um_{0.0};
    double torque_gain_{0.0};
    double efficiency_{0.0};
};

}  // namespace microsteer::sim
