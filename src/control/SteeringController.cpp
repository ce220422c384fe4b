#include "microsteer/control/SteeringController.h"

#include <algorithm>
#include <utility>

#include "microsteer/control/GoalCheck.h"
#include "microsteer/control/PathTools.h"

namespace microsteer::control {
namespace {

PlannerSettings plannerSettings(const ControllerSettings& s) {
    PlannerSettings p;
    p.cell_um = s.planner_cell_um;
    p.border_um = s.planner_border_um;
    return p;
}

}  // namespace

SteeringController::SteeringController(ControllerSettings s)
    : s_(s)
    , paper_(s.paper_window_n)
    , as_coded_(PaperAsCodedSettings::from(s))
    , adaptive_(s)
    , planner_(plannerSettings(s)) {
    follower_.reserve(kMaxPathNodes);
    planned_.reserve(kMaxPathNodes);
    scratch_.reserve(kMaxPathNodes);
}

bool SteeringController::setGoal(Goal g) {
    // Nothing is resampled or reserved for a path that does not fit: a point at 1e12 µm
    // would ask for 10^11 nodes (the field of view is checked by the caller, checkGoal).
    if (!checkGoalSize(g, s_)) {
        clearGoal();
        return false;
    }
    paper_.reset();
    as_coded_.reset();
    planned_.clear();
    following_plan_ = false;
    plan_pending_ = false;
    last_plan_time_s_ = -1e300;
    if (!g.path_um.empty()) {
        const std::vector<LabVec_um> nodes =
            preparePath(g.path_um, s_.node_spacing_um, s_.path_smoothing_um);
        follower_.reserve(nodes.size());
        follower_.setPath(nodes);
        has_goal_ = true;
        goal_is_path_ = true;
        target_um_ = nodes.back();
        phase_ = ControlPhase::FollowingPath;
        return true;
    }
    follower_.clear();
    if (!g.target_um) {
        clearGoal();
        return true;
    }
    has_goal_ = true;
    goal_is_path_ = false;
    target_um_ = *g.target_um;
    phase_ = ControlPhase::Approaching;
    plan_pending_ = s_.planner_enabled;
    return true;
}

void SteeringController::clearGoal() {
    has_goal_ = false;
    goal_is_path_ = false;
    follower_.clear();
    planned_.clear();
    following_plan_ = false;
    plan_pending_ = false;
    phase_ = ControlPhase::Idle;
}

void SteeringController::setSettings(ControllerSettings s) {
    const bool window_changed = s.paper_window_n != s_.paper_window_n;
    const bool as_coded_changed = s.as_coded_velocity_frames != s_.as_coded_velocity_frames ||
                                  s.as_coded_theta_window != s_.as_coded_theta_window ||
                                  s.as_coded_update_every != s_.as_coded_update_every ||
                                  s.as_coded_min_speed_um_s != s_.as_coded_min_speed_um_s;
    const bool planner_changed =
        s.planner_cell_um != s_.planner_cell_um || s.planner_border_um != s_.planner_border_um;
    s_ = s;
    adaptive_.setSettings(s_);
    if (window_changed) {
        paper_.setWindow(s_.paper_window_n);
    }
    if (as_coded_changed) {
        as_coded_ = PaperAsCodedController(PaperAsCodedSettings::from(s_));
    }
    if (planner_changed) {
        planner_ = PathPlanner(plannerSettings(s_));
    }
}

void SteeringController::reset() {
    clearGoal();
    paper_.reset();
    as_coded_.reset();
    adaptive_.reset();
    had_valid_ = false;
    last_valid_time_s_ = -1e300;
}

double SteeringController::clearance_um(double obstacle_radius_um) const {
    return obstacle_radius_um + s_.robot_radius_um + s_.obstacle_margin_um;
}

void SteeringController::planFrom(LabVec_um start_um, std::span<const LabVec_um> obstacles,
                                  double radius_um, double time_s) {
    planner_.plan(start_um, target_um_, obstacles, clearance_um(radius_um), planned_);
    plan_pending_ = false;
    last_plan_time_s_ = time_s;
    if (planned_.size() <= 2) {
        // Straight line: steer at the target itself.
        following_plan_ = false;
        follower_.clear();
        return;
    }
    resamplePathInto(planned_, s_.node_spacing_um, scratch_);
    follower_.setPath(scratch_);
    following_plan_ = true;
}

ControlOutput SteeringController::idleOutput(ControlPhase phase) const {
    ControlOutput out;
    out.phase = phase;
    out.field_on = false;
    switch (s_.mode) {
        case ControllerMode::Adaptive:
            out.offset_estimate_rad = adaptive_.offset().estimate_rad();
            out.offset_confidence = adaptive_.offset().confidence();
            break;
        case ControllerMode::Paper:
            out.offset_estimate_rad = paper_.offset_rad();
            out.offset_confidence = paper_.hasMeasurement() ? 1.0 : 0.0;
            break;
        case ControllerMode::PaperAsCoded:
            out.offset_estimate_rad = as_coded_.offset_rad();
            out.offset_confidence = as_coded_.hasMeasurement() ? 1.0 : 0.0;
            break;
    }
    out.velocity_um_s = adaptive_.velocity().velocity_um_s;
    out.heading_snr = adaptive_.velocity().heading_snr;
    out.window_n = adaptive_.velocity().samples;
    out.node_count = static_cast<int>(follower_.nodes().size());
    out.node_index = follower_.nodeIndex();
    out.aim_point_um = target_um_;
    return out;
}

// The field the coils really applied last (after limits) corrects the adaptive controller's
// record of what it asked for.
void SteeringController::noteAppliedField(const ControlInput& in) {
    if (in.applied_field_mT) {
        const FieldVector_mT& b = *in.applied_field_mT;
        const Vec2 planar{b.x, b.y};
        const bool on = planar.squaredNorm() > 0.0;
        adaptive_.correctLastField(on ? planar.normalized() : Vec2{}, on);
    }
}

// A valid position: the velocity estimate learns from it (restarting after a long gap).
void SteeringController::observeRobot(const ControlInput& in) {
    if (had_valid_ && in.time_s - last_valid_time_s_ > s_.max_track_gap_s) {
        adaptive_.trackLost(in.time_s);
    }
    had_valid_ = true;
    last_valid_time_s_ = in.time_s;
    adaptive_.observe(in.time_s, in.robot_position_um,
                      phase_ != ControlPhase::Holding || s_.learn_offset_while_holding);
}

void SteeringController::replanIfBlocked(const ControlInput& in) {
    const LabVec_um p = in.robot_position_um;
    if (plan_pending_) {
        planFrom(p, in.obstacles_um, in.obstacle_radius_um, in.time_s);
    } else if (s_.planner_enabled && !goal_is_path_ && phase_ == ControlPhase::Approaching &&
               in.time_s - last_plan_time_s_ >= s_.replan_min_interval_s) {
        // Replan when an obstacle moved into the rest of the path (or onto the straight
        // line). Half the margin is tolerated so that jitter does not cause replanning.
        const double check = clearance_um(in.obstacle_radius_um) - 0.5 * s_.obstacle_margin_um;
        const bool blocked =
            following_plan_ ? PathPlanner::pathBlocked(
                                  follower_.nodes(),
                                  static_cast<std::size_t>(std::max(0, follower_.nodeIndex() - 1)),
                                  in.obstacles_um, check)
                            : !PathPlanner::segmentFree(p, target_um_, in.obstacles_um, check);
        if (blocked) {
            planFrom(p, in.obstacles_um, in.obstacle_radius_um, in.time_s);
        }
    }
}

// Moves between approaching, following and holding; returns the point to aim at.
LabVec_um SteeringController::advancePhase(LabVec_um p_ctrl, double distance) {
    LabVec_um aim = target_um_;
    if (phase_ == ControlPhase::Holding && distance > s_.hold_release_um) {
        phase_ = ControlPhase::Approaching;
        following_plan_ = false;
        // A planned detour is stale and goes; the user's own path stays (every node reached)
        // so that it is still drawn until the user clears it. Either way the robot now heads
        // straight back to the end, as before.
        if (!goal_is_path_)
            follower_.clear();
    }
    if (phase_ == ControlPhase::FollowingPath ||
        (phase_ == ControlPhase::Approaching && following_plan_)) {
        const PathAim a =
            follower_.update(p_ctrl, s_.path_following, s_.arrival_threshold_um, s_.lookahead_um);
        aim = a.aim_um;
        if (a.finished) {
            phase_ = ControlPhase::Holding;
            aim = target_um_;
        }
    } else if (phase_ == ControlPhase::Approaching && distance < s_.arrival_threshold_um) {
        phase_ = ControlPhase::Holding;
    }
    return aim;
}

// The field of the chosen controller toward `aim`, and the output that reports it.
ControlOutput SteeringController::steerToward(const ControlInput& in, LabVec_um aim,
                                              double distance) {
    const LabVec_um p = in.robot_position_um;
    Vec2 dir{};
    double bz_fraction = 0.0;
    switch (s_.mode) {
        case ControllerMode::Adaptive:
            dir = adaptive_.fieldDirectionToward(aim);
            break;
        case ControllerMode::Paper:
            dir = paper_.update(in.time_s, p, aim - p);
            break;
        case ControllerMode::PaperAsCoded:
            dir = as_coded_.update(in.time_s, p, aim - p);
            bz_fraction = s_.as_coded_bz_fraction;
            break;
    }
    adaptive_.noteField(in.time_s, dir, true);

    ControlOutput out = idleOutput(phase_);
    out.field_on = true;
    out.field_mT = FieldVector_mT{dir.x * s_.field_magnitude_mT, dir.y * s_.field_magnitude_mT,
                                  bz_fraction * s_.field_magnitude_mT};
    out.aim_point_um = aim;
    out.distance_to_goal_um = distance;
    if (s_.mode == ControllerMode::Paper) {
        out.window_n = paper_.window();
    } else if (s_.mode == ControllerMode::PaperAsCoded) {
        out.window_n = as_coded_.settings().velocity_frames;
    }
    return out;
}

ControlOutput SteeringController::update(const ControlInput& in) {
    noteAppliedField(in);
    if (!in.robot_valid) {
        adaptive_.noteField(in.time_s, {}, false);
        return idleOutput(has_goal_ ? phase_ : ControlPhase::Idle);
    }
    observeRobot(in);

    if (!has_goal_ || phase_ == ControlPhase::Done) {
        adaptive_.noteField(in.time_s, {}, false);
        ControlOutput out = idleOutput(has_goal_ ? phase_ : ControlPhase::Idle);
        out.distance_to_goal_um = has_goal_ ? (target_um_ - in.robot_position_um).norm() : 0.0;
        return out;
    }

    replanIfBlocked(in);
    const LabVec_um p = in.robot_position_um;
    const bool adaptive = s_.mode == ControllerMode::Adaptive;
    const LabVec_um p_ctrl = adaptive ? adaptive_.predictedPosition_um() : p;
    const double distance = (target_um_ - p).norm();
    const LabVec_um aim = advancePhase(p_ctrl, distance);
    if (phase_ == ControlPhase::Holding && goal_is_path_ && s_.end_of_path == EndOfPath::Stop) {
        phase_ = ControlPhase::Done;
        adaptive_.noteField(in.time_s, {}, false);
        ControlOutput out = idleOutput(phase_);
        out.distance_to_goal_um = distance;
        return out;
    }
    return steerToward(in, aim, distance);
}

}  // namespace microsteer::control
