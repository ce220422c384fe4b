#include "microsteer/pipeline/FrameCalibration.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "microsteer/core/Angles.h"

namespace microsteer::pipeline {

FrameCalibration::FrameCalibration(const FrameCalibrationSettings& settings) : settings_(settings) {
    if (settings.headings < 3 || settings.headings > 36)
        throw std::invalid_argument("calibrate-frame: headings must be 3..36");
    if (!(settings.settle_s >= 0.0 && settings.settle_s <= 60.0) ||
        !(settings.measure_s >= 0.2 && settings.measure_s <= 120.0))
        throw std::invalid_argument(
            "calibrate-frame: settle 0..60 s and measure 0.2..120 s per heading");
    if (!(settings.field_magnitude_mT > 0.0 && settings.field_magnitude_mT <= 50.0))
        throw std::invalid_argument("calibrate-frame: the field must be in (0, 50] mT");
    status_.running = true;
    status_.headings = settings.headings;
    status_.samples.reserve(static_cast<std::size_t>(settings.headings));
}

double FrameCalibration::heading_rad(int k) const {
    // Pairs of opposite headings (0, 180, 45, 225, ... for eight): the robot comes back.
    const int n = settings_.headings;
    if (n % 2 != 0)
        return wrapAngle_rad(2.0 * kPi * k / n);
    const int pair = k / 2;
    const double base = 2.0 * kPi * pair / n;
    return wrapAngle_rad(k % 2 == 0 ? base : base + kPi);
}

FieldVector_mT FrameCalibration::update(double time_s, std::optional<LabVec_um> robot_um) {
    if (finished())
        return {};
    if (!heading_start_s_)
        heading_start_s_ = time_s;
    const double since = time_s - *heading_start_s_;
    if (since >= settings_.settle_s && robot_um) {
        t_s_.push_back(time_s);
        p_um_.push_back(*robot_um);
    }
    if (since >= settings_.settle_s + settings_.measure_s) {
        finishHeading();
        if (finished())
            return {};
        heading_start_s_ = time_s;
    }
    const double h = heading_rad(status_.heading_index);
    const double b = settings_.field_magnitude_mT;
    return FieldVector_mT{b * std::cos(h), b * std::sin(h), 0.0};
}

void FrameCalibration::finishHeading() {
    const std::optional<LabVec_um> v = fitVelocity_um_s(t_s_, p_um_);
    const double moved_um = v ? v->norm() * settings_.measure_s : 0.0;
    if (!v || moved_um < settings_.min_displacement_um) {
        std::ostringstream why;
        why.precision(3);
        why << "the robot moved " << moved_um << " um while the field pointed at "
            << radToDeg(heading_rad(status_.heading_index)) << " deg (at least "
            << settings_.min_displacement_um << " um needed): is it a swimmer, and was it tracked?";
        abort(why.str());
        return;
    }
    status_.samples.push_back({heading_rad(status_.heading_index), std::atan2(v->y, v->x)});
    t_s_.clear();
    p_um_.clear();
    if (++status_.heading_index >= settings_.headings)
        finishAll();
}

void FrameCalibration::finishAll() {
    status_.running = false;
    const Result<coils::CameraFrameFit> fit =
        coils::fitCameraToCoilFrame(status_.samples, settings_.limits);
    if (!fit) {
        status_.failure = fit.error().message;
        return;
    }
    status_.fit = fit.value();
}

void FrameCalibration::abort(const std::string& why) {
    if (finished())
        return;
    status_.running = false;
    status_.failure = why;
}

std::optional<LabVec_um> fitVelocity_um_s(std::span<const double> t_s,
                                          std::span<const LabVec_um> p_um) {
    const std::size_t n = t_s.size();
    if (n < 3 || p_um.size() != n)
        return std::nullopt;
    double mean_t = 0.0;
    LabVec_um mean_p{};
    for (std::size_t i = 0; i < n; ++i) {
        mean_t += t_s[i];
        mean_p += p_um[i];
    }
    mean_t /= static_cast<double>(n);
    mean_p = mean_p / static_cast<double>(n);
    double stt = 0.0;
    LabVec_um stp{};
    for (std::size_t i = 0; i < n; ++i) {
        const double dt = t_s[i] - mean_t;
        stt += dt * dt;
        stp += (p_um[i] - mean_p) * dt;
    }
    if (!(stt > 0.0))
        return std::nullopt;
    return stp / stt;
}

}  // namespace microsteer::pipeline
