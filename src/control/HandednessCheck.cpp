#include "microsteer/control/HandednessCheck.h"

#include <cmath>
#include <sstream>

namespace microsteer::control {

namespace {

std::complex<double> unit(double angle_rad) {
    return std::polar(1.0, angle_rad);
}

}  // namespace

HandednessCheck::HandednessCheck(const HandednessCheckSettings& settings) : settings_(settings) {}

void HandednessCheck::reset() {
    start_s_.reset();
    blocks_.clear();
    mirrored_ = 0.0;
    configured_ = 0.0;
    tripped_ = false;
}

void HandednessCheck::add(double time_s, double field_heading_lab_rad, LabVec_um robot_um) {
    if (start_s_ && time_s - *start_s_ >= settings_.block_s)
        closeBlock();
    if (!start_s_) {
        start_s_ = time_s;
        field_sum_ = {};
        field_samples_ = 0;
        first_um_ = robot_um;
    }
    field_sum_ += unit(field_heading_lab_rad);
    ++field_samples_;
    last_um_ = robot_um;
}

void HandednessCheck::closeBlock() {
    start_s_.reset();
    const LabVec_um moved = last_um_ - first_um_;
    const std::complex<double> field = field_sum_ / static_cast<double>(field_samples_);
    if (moved.norm() < settings_.min_block_motion_um ||
        std::abs(field) < settings_.min_field_steadiness)
        return;  // not informative: kept out of the window, which goes on
    blocks_.push_back({std::arg(field), std::atan2(moved.y, moved.x)});
    if (static_cast<int>(blocks_.size()) > settings_.window)
        blocks_.pop_front();
    evaluate();
}

void HandednessCheck::evaluate() {
    if (static_cast<int>(blocks_.size()) < settings_.window)
        return;
    std::complex<double> configured{};
    std::complex<double> mirrored{};
    std::complex<double> doubled{};
    for (const Block& b : blocks_) {
        configured += unit(b.field_heading_rad - b.motion_heading_rad);
        mirrored += unit(b.field_heading_rad + b.motion_heading_rad);
        doubled += unit(2.0 * b.field_heading_rad);
    }
    const double n = static_cast<double>(blocks_.size());
    configured_ = std::abs(configured) / n;
    mirrored_ = std::abs(mirrored) / n;
    const bool spread = std::abs(doubled) / n <= settings_.max_heading_concentration;
    if (spread && mirrored_ >= settings_.min_mirrored_agreement &&
        configured_ <= settings_.max_configured_agreement)
        tripped_ = true;
}

std::string HandednessCheck::describe() const {
    std::ostringstream s;
    s.precision(2);
    s << "over the last " << blocksInWindow()
      << " steady blocks the robot's motion fits a mirrored field (agreement " << mirrored_
      << ") and not the field itself (" << configured_ << ")";
    return s.str();
}

}  // namespace microsteer::control
