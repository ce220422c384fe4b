#include "microsteer/sim/MagneticRoller.h"

#include <Eigen/Geometry>

#include <cmath>

namespace microsteer::sim {

MagneticRoller::MagneticRoller(double moment_angle_rad, double radius_um,
                               double torque_gain_rad_per_s_mT, double rolling_efficiency)
    : radius_um_(radius_um)
    , torque_gain_(torque_gain_rad_per_s_mT)
    , efficiency_(rolling_efficiency) {
    setMomentInPlane(moment_angle_rad);
}

void MagneticRoller::setMomentInPlane(double moment_angle_rad) {
    moment_ = {std::cos(moment_angle_rad), std::sin(moment_angle_rad), 0.0};
}

Eigen::Vector3d MagneticRoller::angularVelocity_rad_s(const FieldVector_mT& b_mT) const {
    // Overdamped rotation: the magnetic torque m × B balances the rotational drag ζ_r Ω.
    return torque_gain_ * moment_.cross(Eigen::Vector3d{b_mT.x, b_mT.y, b_mT.z});
}

LabVec_um MagneticRoller::step(const FieldVector_mT& b_mT, double h_s) {
    const Eigen::Vector3d omega = angularVelocity_rad_s(b_mT);
    const double rate = omega.norm();
    if (rate > 0.0) {
        moment_ = Eigen::AngleAxisd(rate * h_s, omega / rate) * moment_;
        moment_.normalize();  // keeps rounding from growing over millions of steps
    }
    // Rolling on the glass below (contact at -a z): the centre moves at ε a (Ω × z). A
    // rotation about z (the in-plane case) has no such part.
    const double scale = efficiency_ * radius_um_ * h_s;
    return LabVec_um{omega.y() * scale, -omega.x() * scale};
}

}  // namespace microsteer::sim
