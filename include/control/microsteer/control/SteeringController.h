#pragma once
// The controller the loop calls once per tracked frame: goal handling (target, drawn path,
// planned path), phase (approach, follow, hold, done), and the field from the paper's
// Algorithm 1 or the adaptive law. Pure: no I/O, no threads, no allocation per update in
// steady state (buffers are reserved in the constructor and in setGoal).

#include <span>
#include <vector>

#include "microsteer/control/AdaptiveController.h"
#include "microsteer/control/ControlTypes.h"
#include "microsteer/control/ControllerSettings.h"
#include "microsteer/control/PaperAsCodedController.h"
#include "microsteer/control/PaperController.h"
#include "microsteer/control/PathFollower.h"
#include "microsteer/control/PathPlanner.h"

namespace microsteer::control {

class SteeringController {
  public:
    explicit SteeringController(ControllerSettings s = {});

    // A new goal (restarts Algorithm 1 in paper mode; the adaptive offset estimate is kept:
    // the robot is the same). False, and no goal, when checkGoalSize refuses it (GoalCheck.h).
    bool setGoal(Goal g);
    void clearGoal();
    void setSettings(ControllerSettings s);
    const ControllerSettings& settings() const { return s_; }

    ControlOutput update(const ControlInput& in);

    // The nodes being followed (the resampled drawn path, or the planned path).
    std::span<const LabVec_um> pathNodes() const { return follower_.nodes(); }
    // The planner's polyline before resampling (empty without a plan).
    std::span<const LabVec_um> plannedPath() const { return planned_; }
    // Forget everything, including the offset estimate (a different robot).
    void reset();

  private:
    void planFrom(LabVec_um start_um, std::span<const LabVec_um> obstacles, double radius_um,
                  double time_s);
    double clearance_um(double obstacle_radius_um) const;
    ControlOutput idleOutput(ControlPhase phase) const;
    // The steps of update().
    void noteAppliedField(const ControlInput& in);
    void observeRobot(const ControlInput& in);
    void replanIfBlocked(const ControlInput& in);
    LabVec_um advancePhase(LabVec_um p_ctrl_um, double distance_um);
    ControlOutput steerToward(const ControlInput& in, LabVec_um aim_um, double distance_um);

    ControllerSettings s_;
    PaperController paper_;
    PaperAsCodedController as_coded_;
    AdaptiveController adaptive_;
    PathFollower follower_;
    PathPlanner planner_;

    bool has_goal_{false};
    bool goal_is_path_{false};
    LabVec_um target_um_{};
    ControlPhase phase_{ControlPhase::Idle};
    bool plan_pending_{false};
    bool following_plan_{false};
    double last_plan_time_s_{-1e300};
    double last_valid_time_s_{-1e300};
    bool had_valid_{false};
    std::vector<LabVec_um> planned_;
    std::vector<LabVec_um> scratch_;
};

}  // namespace microsteer::control
