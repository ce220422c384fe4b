#include "microsteer/control/PaperController.h"

#include <algorithm>
#include <cmath>

namespace microsteer::control {

PaperController::PaperController(int window_n)
    : window_n_(std::max(2, window_n))
    , positions_(static_cast<std::size_t>(std::max(2, window_n))) {}

void PaperController::reset() {
    positions_.reset();
    field_direction_ = Vec2{1.0, 0.0};
    has_measurement_ = false;
    theta_rad_ = 0.0;
    last_velocity_ = {};
}

void PaperController::setWindow(int window_n) {
    window_n_ = std::max(2, window_n);
    positions_ = VelocityEstimator(static_cast<std::size_t>(window_n_));
    reset();
}

double PaperController::measuredAngle_rad(Vec2 field, LabVec_um velocity_um_s) {
    const Vec2 v{velocity_um_s.x, velocity_um_s.y};
    const double norm = field.norm() * v.norm();
    if (!(norm > 0.0)) {
        return 0.0;
    }
    const double cos_theta = field.dot(v) / norm;
    const double sin_theta = field.cross(v) / norm;
    return std::atan2(sin_theta, cos_theta);
}

Vec2 PaperController::nextFieldDirection(LabVec_um t, double cos_theta, double sin_theta) {
    // Rotation by -theta: [cos sin; -sin cos] t.
    const Vec2 b{cos_theta * t.x + sin_theta * t.y, -sin_theta * t.x + cos_theta * t.y};
    return b.normalized();
}

Vec2 PaperController::update(double time_s, LabVec_um position_um, LabVec_um target_vector_um) {
    positions_.push(time_s, position_um);
    if (static_cast<int>(positions_.size()) < window_n_) {
        return field_direction_;
    }
    last_velocity_ = positions_.lastN(window_n_);
    // The next N positions are measured under the new field only.
    positions_.reset();
    if (!last_velocity_.valid || last_velocity_.velocity_um_s.squaredNorm() <= 0.0 ||
        target_vector_um.squaredNorm() <= 0.0) {
        return field_direction_;
    }
    theta_rad_ = measuredAngle_rad(field_direction_, last_velocity_.velocity_um_s);
    has_measurement_ = true;
    field_direction_ =
        nextFieldDirection(target_vector_um, std::cos(theta_rad_), std::sin(theta_rad_));
    return field_direction_;
}

}  // namespace microsteer::control
