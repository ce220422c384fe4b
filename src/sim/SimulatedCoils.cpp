#include "microsteer/sim/SimulatedCoils.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "DeriveSeed.h"

namespace microsteer::sim {

SimulatedCoils::SimulatedCoils(std::shared_ptr<World> world, const SimulationSettings& settings)
    : world_(std::move(world))
    , settings_((settings.validate(), settings))
    , rng_(deriveSeed(settings_.seed, SeedStream::Coils)) {
    world_->setCoilCurrents(CoilCurrents_A{});
}

SimulatedCoils::~SimulatedCoils() {
    safeStop();
}

void SimulatedCoils::zeroLocked() const {
    armed_ = false;
    commanded_A_ = CoilCurrents_A{};
    world_->setCoilCurrents(commanded_A_);
}

void SimulatedCoils::checkFaultLocked() const {
    // status() is const but a real amplifier's status read is where a fault shows up, so
    // the one-shot fault fires from here too.
    if (fault_fired_ || !settings_.overcurrent_fault_at_s ||
        world_->time_s() < *settings_.overcurrent_fault_at_s) {
        return;
    }
    fault_fired_ = true;
    fault_flags_ |= static_cast<std::uint32_t>(coils::CoilFault::Overcurrent);
    zeroLocked();
    message_ = "simulated amplifier reports overcurrent: coils stopped; arm() again to resume";
}

// A simulated amplifier answers at once: armed on return, as the lockstep trials rely on.
void SimulatedCoils::requestArm() {
    const std::lock_guard lock(mutex_);
    checkFaultLocked();
    fault_flags_ = 0;
    armed_ = true;
    message_ = "armed";
}

coils::ArmProgress SimulatedCoils::armProgress() const {
    const std::lock_guard lock(mutex_);
    checkFaultLocked();
    return armed_ ? coils::ArmProgress::armed() : coils::ArmProgress{};
}

Result<void> SimulatedCoils::apply(const CoilCurrents_A& currents_A) {
    const std::lock_guard lock(mutex_);
    checkFaultLocked();
    if (fault_flags_ != 0) {
        return makeError(ErrorCategory::Fatal, message_);
    }
    if (!armed_) {
        return makeError(ErrorCategory::InvalidArgument,
                         "simulated coils are disarmed: arm() before apply()");
    }
    for (std::size_t i = 0; i < currents_A.size(); ++i) {
        if (!std::isfinite(currents_A[i]) ||
            std::abs(currents_A[i]) > settings_.coil_current_limit_A) {
            std::ostringstream s;
            s << "simulated coils: current " << currents_A[i] << " A on channel " << i
              << " exceeds the limit of " << settings_.coil_current_limit_A
              << " A; limit the command before apply()";
            return makeError(ErrorCategory::InvalidArgument, s.str());
        }
    }
    commanded_A_ = currents_A;
    world_->setCoilCurrents(currents_A);
    return {};
}

void SimulatedCoils::safeStop() noexcept {
    try {
        const std::lock_guard lock(mutex_);
        zeroLocked();
        if (fault_flags_ == 0) {
            message_ = "safe-stopped: disarmed with zero current";
        }
    } catch (...) {
        // Locking cannot fail in practice; a safe stop must never throw.
        armed_ = false;
    }
}

coils::CoilStatus SimulatedCoils::status() const {
    coils::CoilStatus s;
    statusInto(s);
    return s;
}

void SimulatedCoils::statusInto(coils::CoilStatus& s) const {
    const std::lock_guard lock(mutex_);
    checkFaultLocked();
    s.connected = true;
    s.armed = armed_;
    s.commanded_A = commanded_A_;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        s.measured_A[i] = commanded_A_[i] + settings_.measured_current_noise_A * normal_(rng_);
    }
    s.temperature_C = settings_.temperature_C;
    s.fault_flags = fault_flags_;
    s.message = message_;
}

std::string SimulatedCoils::describe() const {
    std::ostringstream s;
    s << "simulated coils (6 channels, limit " << settings_.coil_current_limit_A << " A, lag "
      << settings_.coil_time_constant_s * 1e3 << " ms, latency "
      << settings_.actuation_latency_s * 1e3 << " ms)";
    return s.str();
}

}  // namespace microsteer::sim
