#include "microsteer/sim/World.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "DeriveSeed.h"
#include "microsteer/core/Angles.h"
#include "microsteer/sim/NearWall.h"
#include "microsteer/sim/StokesEinstein.h"

namespace microsteer::sim {

namespace {

// Soft repulsion: overlapping particles (closer than the sum of radii plus a skin) are pushed
// apart by overlap * h / tau each step. tau = 4 internal steps is fast enough that a swimmer
// pushing head-on at 8 um/s stays ~0.1 um outside contact, and slow enough to be stable.
constexpr double kRepulsionSkin_um = 0.1;
constexpr double kRepulsionStepsPerTau = 4.0;
// Distractors are placed at least this far from each other and from the robot.
constexpr double kPlacementClearance_um = 6.0;

double lagFactor(double step_s, double tau_s) {
    return tau_s > 0.0 ? 1.0 - std::exp(-step_s / tau_s) : 1.0;
}

// Swimmers carry the Ni + Pt cap, which sets how close to the wall they sediment.
bool isCapped(ParticleKind kind) {
    return kind == ParticleKind::Robot || kind == ParticleKind::OtherSwimmer;
}

struct WallFactors {
    double translation{1.0};
    double yaw{1.0};
};

WallFactors wallFactors(const SimulationSettings& s, ParticleKind kind, double radius_um) {
    if (!s.near_wall) {
        return {};
    }
    const double gap = wallGapOverRadius(s, radius_um, isCapped(kind));
    return {parallelTranslationDragFactor(gap), normalAxisRotationDragFactor(gap)};
}

}  // namespace

World::World(SimulationSettings settings)
    : settings_((settings.validate(), std::move(settings)))
    , step_s_(settings_.internal_step_s)
    , lag_factor_(lagFactor(step_s_, settings_.coil_time_constant_s))
    , offset_walk_amplitude_(degToRad(settings_.offset_drift_deg_per_min) *
                             std::sqrt(step_s_ / 60.0))
    , offset_trend_per_step_rad_(degToRad(settings_.offset_steady_drift_deg_per_min) * step_s_ /
                                 60.0)
    , magnetic_(settings_)
    , rng_(deriveSeed(settings_.seed, SeedStream::World)) {
    const LabVec_um view_max_um =
        settings_.imageToLab().toLab(PixelVec{settings_.width_px - 1.0, 0.0});
    chamber_min_um_ = {settings_.chamber_margin_um, settings_.chamber_margin_um};
    chamber_max_um_ = view_max_um - chamber_min_um_;
    inbox_.reserve(64);
    placeParticles();
}

double World::translationalDiffusion_um2_s() const {
    return sim::translationalDiffusion_um2_s(settings_.bead_radius_um, settings_.temperature_C,
                                             settings_.viscosity_mPa_s) /
           wallFactors(settings_, ParticleKind::Robot, settings_.bead_radius_um).translation;
}

double World::rotationalDiffusion_rad2_s() const {
    return sim::rotationalDiffusion_rad2_s(settings_.bead_radius_um, settings_.temperature_C,
                                           settings_.viscosity_mPa_s) /
           wallFactors(settings_, ParticleKind::Robot, settings_.bead_radius_um).yaw;
}

bool World::isFree(LabVec_um p, double radius_um, double clearance_um) const {
    return std::all_of(particles_.begin(), particles_.end(), [&](const Particle& q) {
        return (q.position_um - p).norm() >= q.radius_um + radius_um + clearance_um;
    });
}

void World::placeParticles() {
    const ImageToLab geometry = settings_.imageToLab();
    const LabVec_um view_max_um = geometry.toLab(PixelVec{settings_.width_px - 1.0, 0.0});
    const double brownian = settings_.brownian ? 1.0 : 0.0;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto uniformAngle = [&] { return kPi - 2.0 * kPi * unit(rng_); };  // (-pi, pi]

    const auto make = [&](ParticleKind kind, double radius_um) {
        Particle p;
        p.kind = kind;
        p.radius_um = radius_um;
        const WallFactors wall = wallFactors(settings_, kind, radius_um);
        p.translation_drag_factor = wall.translation;
        p.yaw_drag_factor = wall.yaw;
        const double dt = sim::translationalDiffusion_um2_s(radius_um, settings_.temperature_C,
                                                            settings_.viscosity_mPa_s) /
                          wall.translation;
        const double dr = sim::rotationalDiffusion_rad2_s(radius_um, settings_.temperature_C,
                                                          settings_.viscosity_mPa_s) /
                          wall.yaw;
        p.sqrt_2Dt_dt = brownian * std::sqrt(2.0 * dt * step_s_);
        p.sqrt_2Dr_dt = brownian * std::sqrt(2.0 * dr * step_s_);
        return p;
    };

    // The robot first: id 0.
    Particle robot = make(ParticleKind::Robot, settings_.bead_radius_um);
    robot.position_um = startPosition_um();
    robot.heading_rad = wrapAngle_rad(degToRad(settings_.start_heading_deg));
    robot.offset_rad =
        settings_.offset_deg ? wrapAngle_rad(degToRad(*settings_.offset_deg)) : uniformAngle();
    robot.speed_um_s = settings_.speed_um_s;
    robot.turn_rate_rad_s = degToRad(settings_.intrinsic_turn_rate_deg_s);
    robot.magnetic = true;
    robot.roller = rollerFor(robot);
    particles_.push_back(robot);

    const auto placeAnywhere = [&](Particle& p) {
        // Rejection sampling; in a crowded view the last candidate is taken (repulsion then
        // separates the pair within a few steps).
        for (int attempt = 0; attempt < 1000; ++attempt) {
            p.position_um = {p.radius_um + unit(rng_) * (view_max_um.x - 2.0 * p.radius_um),
                             p.radius_um + unit(rng_) * (view_max_um.y - 2.0 * p.radius_um)};
            keepInChamber(p);
            if (isFree(p.position_um, p.radius_um, kPlacementClearance_um)) {
                return;
            }
        }
    };

    const int swimmers = static_cast<int>(
        std::floor(settings_.distractor_count * settings_.distractor_swimmer_fraction + 1e-9));
    for (int i = 0; i < settings_.distractor_count; ++i) {
        const bool swims = i < swimmers;
        Particle p = make(swims ? ParticleKind::OtherSwimmer : ParticleKind::PassiveBead,
                          settings_.bead_radius_um);
        p.heading_rad = uniformAngle();
        if (swims) {
            // Same kind of Janus bead as the robot: magnetic, its own offset, speed and curl.
            p.magnetic = true;
            p.offset_rad = uniformAngle();
            p.speed_um_s = settings_.speed_um_s * (0.6 + 0.6 * unit(rng_));
            const double sign = unit(rng_) < 0.5 ? -1.0 : 1.0;
            p.turn_rate_rad_s =
                sign * degToRad(settings_.intrinsic_turn_rate_deg_s) * (0.5 + unit(rng_));
            p.roller = rollerFor(p);
        }
        placeAnywhere(p);
        particles_.push_back(p);
    }
    for (int i = 0; i < settings_.debris_count; ++i) {
        // Dust and fragments: smaller, irregular sizes, stuck to the glass.
        Particle p = make(ParticleKind::Debris, 0.6 + 1.2 * unit(rng_));
        p.sqrt_2Dt_dt = 0.0;
        p.sqrt_2Dr_dt = 0.0;
        p.heading_rad = uniformAngle();
        placeAnywhere(p);
        particles_.push_back(p);
    }
}

void World::setCoilCurrents(const CoilCurrents_A& currents_A) {
    const double effective = time_s() + settings_.actuation_latency_s;
    const std::lock_guard lock(command_mutex_);
    // A newer command for the same (or an earlier) moment supersedes the queued one, so a loop
    // that commands faster than the world advances cannot grow the queue.
    if (!inbox_.empty() && inbox_.back().effective_time_s >= effective) {
        inbox_.back().currents_A = currents_A;
        return;
    }
    inbox_.push_back({effective, currents_A});
}

void World::applyDueCommands(double now_s) {
    // Half a step of tolerance so a command due "now" is not postponed by rounding.
    while (!due_.empty() && due_.front().effective_time_s <= now_s + 0.5 * step_s_) {
        Eigen::Map<const Eigen::Matrix<double, static_cast<int>(kCoilCount), 1>> i(
            due_.front().currents_A.data());
        const Eigen::Vector3d b = settings_.actuation_mT_per_A * i;
        field_target_ = {b.x(), b.y(), b.z()};
        due_.pop_front();
    }
}

void World::advance(double dt_s) {
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
        return;
    }
    const std::lock_guard state_lock(state_mutex_);
    {
        const std::lock_guard lock(command_mutex_);
        for (const PendingCommand& c : inbox_) {
            if (!due_.empty() && due_.back().effective_time_s >= c.effective_time_s) {
                due_.back().currents_A = c.currents_A;
            } else {
                due_.push_back(c);
            }
        }
        inbox_.clear();
    }
    target_time_s_ += dt_s;
    // Whole internal steps only, so trajectories do not depend on how time is sliced.
    while (static_cast<double>(steps_ + 1) * step_s_ <= target_time_s_ + 1e-9 * step_s_) {
        applyDueCommands(static_cast<double>(steps_) * step_s_);
        step();
        ++steps_;
    }
    published_time_s_.store(static_cast<double>(steps_) * step_s_, std::memory_order_release);
}

void World::step() {
    const double h = step_s_;
    field_.x += (field_target_.x - field_.x) * lag_factor_;
    field_.y += (field_target_.y - field_.y) * lag_factor_;
    field_.z += (field_target_.z - field_.z) * lag_factor_;

    // Soft repulsion (pairwise: a dozen particles, so O(N^2) is cheapest).
    const double closure = 1.0 / kRepulsionStepsPerTau;
    for (Particle& p : particles_) {
        p.push_um = {};
    }
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        for (std::size_t j = i + 1; j < particles_.size(); ++j) {
            Particle& a = particles_[i];
            Particle& b = particles_[j];
            const LabVec_um d = b.position_um - a.position_um;
            const double contact = a.radius_um + b.radius_um + kRepulsionSkin_um;
            const double dist2 = d.squaredNorm();
            if (dist2 >= contact * contact) {
                continue;
            }
            const double dist = std::sqrt(dist2);
            const LabVec_um n = dist > 1e-9 ? d / dist : LabVec_um{1.0, 0.0};
            const double overlap = (contact - dist) * closure;
            const bool a_fixed = a.kind == ParticleKind::Debris;
            const bool b_fixed = b.kind == ParticleKind::Debris;
            if (a_fixed && b_fixed) {
                continue;
            }
            const double share_a = a_fixed ? 0.0 : (b_fixed ? 1.0 : 0.5);
            a.push_um -= n * (overlap * share_a);
            b.push_um += n * (overlap * (1.0 - share_a));
        }
    }

    for (Particle& p : particles_) {
        if (p.kind == ParticleKind::Debris) {
            continue;
        }
        double dphi = p.turn_rate_rad_s * h;  // 0 for passive beads
        if (p.magnetic) {
            // The magnetic model (MagneticModel.h): torque, tilt and what the tilt does to
            // the propulsion.
            const MagneticResponse m =
                magnetic_.respond(field_, p.heading_rad, p.offset_rad, p.yaw_drag_factor);
            dphi += m.yaw_rate_rad_s * h;
            p.propulsion_turn_rad = m.propulsion_turn_rad;
            p.speed_factor = m.speed_factor;
        }
        const LabVec_um propulsion = LabVec_um::fromAngle(p.heading_rad + p.propulsion_turn_rad,
                                                          p.speed_um_s * p.speed_factor * h);
        const double nx = normal_(rng_);
        const double ny = normal_(rng_);
        const double nphi = normal_(rng_);
        p.position_um += propulsion + p.push_um + LabVec_um{nx, ny} * p.sqrt_2Dt_dt;
        if (p.magnetic)
            p.position_um += p.roller.step(field_, h);
        p.heading_rad = wrapAngle_rad(p.heading_rad + dphi + nphi * p.sqrt_2Dr_dt);
        keepInChamber(p);
        if (p.kind == ParticleKind::Robot) {
            double walk = offset_trend_per_step_rad_;
            if (offset_walk_amplitude_ > 0.0) {
                walk += offset_walk_amplitude_ * normal_(rng_);
            }
            p.offset_rad = wrapAngle_rad(p.offset_rad + walk);
        }
    }
}

MagneticRoller World::rollerFor(const Particle& p) const {
    // The moment starts in the plane, where the swimmer's model has it (heading + offset).
    return MagneticRoller(p.heading_rad + p.offset_rad, p.radius_um,
                          settings_.torque_gain_rad_per_s_mT, settings_.rolling_efficiency);
}

LabVec_um World::startPosition_um() const {
    return settings_.start_position_um.value_or(settings_.imageToLab().toLab(
        PixelVec{(settings_.width_px - 1) / 2.0, (settings_.height_px - 1) / 2.0}));
}

void World::keepInChamber(Particle& p) const {
    if (!settings_.chamber_walls)
        return;
    // A hard wall: the part of a step that went through it is mirrored back (the reflecting
    // boundary of Brownian motion). The heading is kept: a swimmer pushing on the wall slides
    // along it until rotational diffusion or its own curl turns it away, as at a channel side.
    const auto reflect = [](double& x, double lo, double hi) {
        if (x < lo)
            x = 2.0 * lo - x;
        if (x > hi)
            x = 2.0 * hi - x;
        x = std::clamp(x, lo, hi);  // a step longer than the chamber (never with sane settings)
    };
    reflect(p.position_um.x, chamber_min_um_.x + p.radius_um, chamber_max_um_.x - p.radius_um);
    reflect(p.position_um.y, chamber_min_um_.y + p.radius_um, chamber_max_um_.y - p.radius_um);
}

void World::resetRobot() {
    const std::lock_guard lock(state_mutex_);
    Particle& robot = particles_.front();
    robot.position_um = startPosition_um();
    robot.heading_rad = wrapAngle_rad(degToRad(settings_.start_heading_deg));
    robot.roller.setMomentInPlane(robot.heading_rad + robot.offset_rad);
    keepInChamber(robot);
}

FieldVector_mT World::field_mT() const {
    const std::lock_guard lock(state_mutex_);
    return field_;
}

GroundTruth World::groundTruth() const {
    GroundTruth out;
    groundTruth(out);
    return out;
}

void World::groundTruth(GroundTruth& out) const {
    const ImageToLab geometry = settings_.imageToLab();
    const double w = settings_.width_px;
    const double h = settings_.height_px;
    const std::lock_guard lock(state_mutex_);
    out.time_s = static_cast<double>(steps_) * step_s_;
    out.field_mT = field_;
    out.particles.resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const Particle& p = particles_[i];
        ParticleTruth& t = out.particles[i];
        t.id = static_cast<int>(i);
        t.kind = p.kind;
        t.position_um = p.position_um;
        // What the camera sees: the in-plane direction of propulsion (the heading unless the
        // field tilts the swimmer), and the moment's in-plane angle from it.
        t.heading_rad = wrapAngle_rad(p.heading_rad + p.propulsion_turn_rad);
        t.moment_offset_rad =
            p.magnetic ? wrapAngle_rad(p.offset_rad - p.propulsion_turn_rad) : 0.0;
        t.radius_um = p.radius_um;
        const PixelVec px = geometry.toPixels(p.position_um);
        t.in_view = px.x >= -0.5 && px.x < w - 0.5 && px.y >= -0.5 && px.y < h - 0.5;
    }
}

}  // namespace microsteer::sim
