#pragma once
// A small kinematic model of the robot for the controller tests (independent of src/sim):
//   dphi/dt = omega0 + k |B| sin(theta_B - phi - alpha) + sqrt(2 D_r) xi
//   dx/dt   = v0 (cos phi, sin phi) + sqrt(2 D_t) eta
// with seeded noise, and a tracker that reports the position with Gaussian noise.

#include <cmath>
#include <random>

#include "microsteer/core/Angles.h"
#include "microsteer/core/Coils.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::control::testing {

struct SwimmerParams {
    double speed_um_s{8.0};
    double alpha_rad{0.0};
    double alpha_drift_rad_s{0.0};       // steady trend of the offset
    double torque_gain_rad_s_mT{6.0};    // alignment at 1 mT in about 0.5 s
    double omega0_rad_s{degToRad(6.0)};  // intrinsic turning
    double rot_diffusion_rad2_s{0.013};
    double trans_diffusion_um2_s{0.09};
    double position_noise_um{0.1 * 0.345};  // 0.1 px tracker noise
    double step_s{1e-3};
};

class KinematicSwimmer {
  public:
    KinematicSwimmer(SwimmerParams p, LabVec_um start_um, double heading_rad, unsigned seed)
        : p_(p), pos_(start_um), phi_(heading_rad), alpha_(p.alpha_rad), rng_(seed) {}

    void advance(double duration_s, FieldVector_mT field, bool on) {
        const int steps = std::max(1, static_cast<int>(std::lround(duration_s / p_.step_s)));
        const double h = duration_s / steps;
        const double b = on ? std::hypot(field.x, field.y) : 0.0;
        const double theta_b = std::atan2(field.y, field.x);
        const double sr = std::sqrt(2.0 * p_.rot_diffusion_rad2_s * h);
        const double st = std::sqrt(2.0 * p_.trans_diffusion_um2_s * h);
        for (int i = 0; i < steps; ++i) {
            const double dphi = (p_.omega0_rad_s +
                                 p_.torque_gain_rad_s_mT * b * std::sin(theta_b - phi_ - alpha_)) *
                                    h +
                                sr * n_(rng_);
            pos_ += LabVec_um::fromAngle(phi_, p_.speed_um_s * h) +
                    LabVec_um{st * n_(rng_), st * n_(rng_)};
            phi_ = wrapAngle_rad(phi_ + dphi);
            alpha_ = wrapAngle_rad(alpha_ + p_.alpha_drift_rad_s * h);
        }
    }

    LabVec_um measured() {
        return pos_ + LabVec_um{p_.position_noise_um * n_(rng_), p_.position_noise_um * n_(rng_)};
    }
    LabVec_um position_um() const { return pos_; }
    double heading_rad() const { return phi_; }
    double alpha_rad() const { return alpha_; }

  private:
    SwimmerParams p_;
    LabVec_um pos_;
    double phi_;
    double alpha_;
    std::mt19937 rng_;
    std::normal_distribution<double> n_{0.0, 1.0};
};

}  // namespace microsteer::control::testing
