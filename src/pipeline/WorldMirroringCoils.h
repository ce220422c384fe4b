#pragma once
// The simulated microscope with a real (or emulated) amplifier: the amplifier's measured
// currents are mirrored into the simulated world, so the robot on screen answers the currents
// that really left the amplifier, limits, slew, watchdog and faults included. Every call is
// forwarded unchanged; the mirroring happens when the loop reads the status each frame.

#include <memory>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/sim/World.h"

namespace microsteer::pipeline {

class WorldMirroringCoils final : public coils::CoilDriver {
  public:
    WorldMirroringCoils(std::unique_ptr<coils::CoilDriver> amplifier,
                        std::shared_ptr<sim::World> world)
        : amplifier_(std::move(amplifier)), world_(std::move(world)) {}
    ~WorldMirroringCoils() override { safeStop(); }

    void requestArm() override { amplifier_->requestArm(); }
    coils::ArmProgress armProgress() const override { return amplifier_->armProgress(); }
    Result<void> apply(const CoilCurrents_A& currents_A) override {
        return amplifier_->apply(currents_A);
    }
    Result<void> applyWaveform(const CoilWaveform_A& waveform) override {
        return amplifier_->applyWaveform(waveform);
    }
    bool rendersWaveforms() const override { return amplifier_->rendersWaveforms(); }
    bool canRender(const CoilWaveform_A& waveform) const override {
        return amplifier_->canRender(waveform);
    }
    void safeStop() noexcept override {
        amplifier_->safeStop();
        world_->setCoilCurrents(CoilCurrents_A{});
    }
    coils::CoilStatus status() const override {
        coils::CoilStatus s;
        statusInto(s);
        return s;
    }
    void statusInto(coils::CoilStatus& out) const override {
        amplifier_->statusInto(out);
        world_->setCoilCurrents(out.connected ? out.measured_A : CoilCurrents_A{});
    }
    coils::AcceptedCurrents acceptedCurrents() const override {
        return amplifier_->acceptedCurrents();
    }
    std::string describe() const override {
        return amplifier_->describe() + ", mirrored into the simulated world";
    }

  private:
    std::unique_ptr<coils::CoilDriver> amplifier_;
    std::shared_ptr<sim::World> world_;
};

}  // namespace microsteer::pipeline
