#include "microsteer/control/HandednessCheck.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "microsteer/core/Angles.h"

namespace microsteer::control {

HandednessCheck::HandednessCheck(const HandednessCheckSettings& settings) : settings_(settings) {}

void HandednessCheck::reset() {
    start_s_.reset();
    previous_.reset();
    votes_.clear();
    tripped_ = false;
}

int HandednessCheck::againstInWindow() const {
    return static_cast<int>(std::count(votes_.begin(), votes_.end(), true));
}

void HandednessCheck::add(double time_s, double field_heading_lab_rad, LabVec_um robot_um) {
    if (start_s_ && time_s - *start_s_ >= settings_.block_s)
        closeBlock();
    if (!start_s_) {
        start_s_ = time_s;
        sum_cos_ = 0.0;
        sum_sin_ = 0.0;
        first_um_ = robot_um;
    }
    sum_cos_ += std::cos(field_heading_lab_rad);
    sum_sin_ += std::sin(field_heading_lab_rad);
    last_um_ = robot_um;
}

void HandednessCheck::closeBlock() {
    const LabVec_um moved = last_um_ - first_um_;
    Block block;
    block.field_heading_rad = std::atan2(sum_sin_, sum_cos_);
    block.motion_heading_rad = std::atan2(moved.y, moved.x);
    block.moved_enough = moved.norm() >= settings_.min_block_motion_um;
    // The next block starts where this one ended, so no motion is lost between them.
    start_s_.reset();
    if (previous_ && previous_->moved_enough && block.moved_enough) {
        const double field_turn =
            radToDeg(wrapAngle_rad(block.field_heading_rad - previous_->field_heading_rad));
        const double motion_turn =
            radToDeg(wrapAngle_rad(block.motion_heading_rad - previous_->motion_heading_rad));
        const auto clear = [&](double turn) {
            return std::abs(turn) >= settings_.min_turn_deg &&
                   std::abs(turn) <= settings_.max_turn_deg;
        };
        if (clear(field_turn) && clear(motion_turn)) {
            votes_.push_back(field_turn * motion_turn < 0.0);
            if (static_cast<int>(votes_.size()) > settings_.window)
                votes_.pop_front();
            if (againstInWindow() >= settings_.against_to_trip)
                tripped_ = true;
        }
    }
    previous_ = block;
}

std::string HandednessCheck::describe() const {
    std::ostringstream s;
    s << againstInWindow() << " of the last " << comparisonsInWindow()
      << " clear turns of the field";
    return s.str();
}

}  // namespace microsteer::control
