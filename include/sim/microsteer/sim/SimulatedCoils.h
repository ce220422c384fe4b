#pragma once
// The simulated amplifier and coils: a CoilDriver that writes its currents into the World
// (which applies B = M I through the latency and the first-order lag).
//
// Safety contract as for every CoilDriver: disarmed with zero current at start, apply()
// refused while disarmed or beyond the current limit, safeStop() zeroes and disarms and never
// throws, the destructor safe-stops. Fault knob: overcurrent_fault_at_s makes the "amplifier"
// report Overcurrent and safe-stop once simulated time reaches it (re-arm clears it).

#include <memory>
#include <mutex>
#include <random>
#include <string>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/sim/World.h"

namespace microsteer::sim {

class SimulatedCoils final : public coils::CoilDriver {
  public:
    SimulatedCoils(std::shared_ptr<World> world, const SimulationSettings& settings);
    ~SimulatedCoils() override;

    void requestArm() override;
    coils::ArmProgress armProgress() const override;
    Result<void> apply(const CoilCurrents_A& currents_A) override;
    void safeStop() noexcept override;
    coils::CoilStatus status() const override;
    void statusInto(coils::CoilStatus& out) const override;
    std::string describe() const override;

  private:
    // Fires the overcurrent fault once its time has come; call with mutex_ held.
    void checkFaultLocked() const;
    void zeroLocked() const;

    std::shared_ptr<World> world_;
    const SimulationSettings settings_;
    mutable std::mutex mutex_;
    mutable bool armed_{false};
    mutable bool fault_fired_{false};
    mutable std::uint32_t fault_flags_{0};
    mutable CoilCurrents_A commanded_A_{};
    mutable std::string message_{"disarmed"};
    mutable std::mt19937_64 rng_;
    mutable std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace microsteer::sim
