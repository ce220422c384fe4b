#pragma once
// The simulated sample: the robot (particle id 0), passive beads, other swimmers and debris,
// moving under the coils' field. Lab frame in micrometres exactly as ImageToLab defines it;
// the view is the rectangle the camera sees (see SimulationSettings::imageToLab()).
//
// Threads: setCoilCurrents() may be called from any thread (the loop thread) while another
// thread (the camera's) calls advance() and groundTruth(). Commands go through their own
// small mutex, so the loop never waits for an integration step.

#include <atomic>
#include <cstdint>
#include <deque>
#include <mutex>
#include <random>
#include <vector>

#include "microsteer/core/Coils.h"
#include "microsteer/core/GroundTruth.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/sim/MagneticRoller.h"
#include "microsteer/sim/MagneticModel.h"
#include "microsteer/sim/SimulationSettings.h"

namespace microsteer::sim {

class World {
  public:
    // Throws std::invalid_argument for impossible settings (start-up only).
    explicit World(SimulationSettings settings);

    // The currents take effect actuation_latency_s of simulated time from now; the field
    // then follows B = M I through the first-order lag.
    void setCoilCurrents(const CoilCurrents_A& currents_A);

    // Integrates dt_s of simulated time with Euler-Maruyama at the fixed internal step.
    // Simulated time advances in whole internal steps; the remainder carries to the next call.
    void advance(double dt_s);

    // Puts the robot back where it started (the middle of the view by default), heading as at
    // the start: "Reset robot" in the app, after it swam away or stuck to a wall.
    void resetRobot();

    GroundTruth groundTruth() const;
    // The same into a reused object (no allocation once its vector has grown).
    void groundTruth(GroundTruth& out) const;

    double time_s() const { return published_time_s_.load(std::memory_order_acquire); }
    FieldVector_mT field_mT() const;

    const SimulationSettings& settings() const { return settings_; }
    ImageToLab imageToLab() const { return settings_.imageToLab(); }
    // The robot's diffusion: Stokes-Einstein at the configured temperature and viscosity,
    // divided by the wall's drag factors at its gap when settings.near_wall (NearWall.h;
    // rotational: about the wall normal, the heading's).
    double translationalDiffusion_um2_s() const;
    double rotationalDiffusion_rad2_s() const;

  private:
    struct Particle {
        ParticleKind kind{ParticleKind::PassiveBead};
        LabVec_um position_um{};
        double heading_rad{0.0};
        double offset_rad{0.0};
        double radius_um{0.0};
        double speed_um_s{0.0};
        double turn_rate_rad_s{0.0};
        bool magnetic{false};
        double sqrt_2Dt_dt{0.0};  // per-step Brownian amplitudes
        double sqrt_2Dr_dt{0.0};
        LabVec_um push_um{};      // repulsion displacement of the current step
        MagneticRoller roller{};  // rolling on the glass in a field out of the plane
        // Drag near the wall over the bulk drag (1 without the wall): translation along it and
        // rotation about its normal.
        double translation_drag_factor{1.0};
        double yaw_drag_factor{1.0};
        // What the field's tilt makes of the propulsion this step (MagneticResponse).
        double propulsion_turn_rad{0.0};
        double speed_factor{1.0};
    };
    struct PendingCommand {
        double effective_time_s;
        CoilCurrents_A currents_A;
    };

    void placeParticles();
    bool isFree(LabVec_um p, double radius_um, double clearance_um) const;
    void step();
    void applyDueCommands(double now_s);
    // Reflects a particle that crossed a chamber wall back inside (no-op without walls).
    void keepInChamber(Particle& p) const;
    LabVec_um startPosition_um() const;
    MagneticRoller rollerFor(const Particle& p) const;

    const SimulationSettings settings_;
    const double step_s_;
    const double lag_factor_;             // 1 - exp(-h / tau)
    const double offset_walk_amplitude_;  // sqrt(2 D_alpha h)
    const double offset_trend_per_step_rad_;
    const MagneticModel magnetic_;
    // The chamber's inner corners (lab frame); used only with settings_.chamber_walls.
    LabVec_um chamber_min_um_{};
    LabVec_um chamber_max_um_{};

    mutable std::mutex state_mutex_;  // particles, field, time (camera thread vs readers)
    std::vector<Particle> particles_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    std::uint64_t steps_{0};
    double target_time_s_{0.0};
    FieldVector_mT field_{};
    FieldVector_mT field_target_{};
    std::deque<PendingCommand> due_;  // taken from the inbox, waiting for their time

    std::mutex command_mutex_;  // only the inbox
    std::vector<PendingCommand> inbox_;
    std::atomic<double> published_time_s_{0.0};
};

}  // namespace microsteer::sim
