// Issue 18.3 at the pipeline's seam: the loop's limiter gets min(configured, the device's own
// limit) on the device's wire grid, and a configured limit above the 5 A cap fails at load.
#include <gtest/gtest.h>

#include <string>

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/SettingsJson.h"

namespace microsteer::pipeline {
namespace {

// A connected device that accepts `max_abs_A` per coil on `encoding`'s grid.
class AcceptingCoils final : public coils::CoilDriver {
  public:
    explicit AcceptingCoils(coils::AcceptedCurrents accepted) : accepted_(accepted) {}
    void requestArm() override {}
    coils::ArmProgress armProgress() const override { return coils::ArmProgress::armed(); }
    Result<void> apply(const CoilCurrents_A&) override { return {}; }
    void safeStop() noexcept override {}
    coils::CoilStatus status() const override { return {}; }
    std::string describe() const override { return "accepting coils"; }
    coils::AcceptedCurrents acceptedCurrents() const override { return accepted_; }

  private:
    coils::AcceptedCurrents accepted_;
};

TEST(EffectiveCoilLimits, TheLimiterGetsTheSmallerOfConfigurationAndDevice) {
    coils::AcceptedCurrents accepted;
    accepted.max_abs_A = {0.5, 0.5, 3.0, 3.0, 2.0, 0.001};
    accepted.encoding = CurrentEncoding::Milliamps;
    const AcceptingCoils device(accepted);
    CoilSettings settings;  // 2 A per coil configured
    settings.limits.max_abs_A[4] = 1.0015;
    Result<coils::FieldCommander> commander = makeFieldCommander(settings, device);
    ASSERT_TRUE(commander.ok()) << commander.error().message;
    const CoilCurrents_A want{0.5, 0.5, 2.0, 2.0, 1.001, 0.001};
    EXPECT_EQ(commander->limits().max_abs_A, want);
    EXPECT_EQ(commander->encoding(), CurrentEncoding::Milliamps);
    // A strong request: every coil within the effective limit, on whole milliamperes.
    const coils::CommandedCurrents c =
        commander->command({5.0, -5.0, 5.0}, std::chrono::seconds(10));
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        EXPECT_LE(std::abs(c.currents_A[k]), want[k]) << k;
        EXPECT_EQ(c.currents_A[k],
                  quantiseTowardZero_A(CurrentEncoding::Milliamps, c.currents_A[k]));
    }
}

TEST(EffectiveCoilLimits, ADeviceWithoutALimitLeavesTheConfigurationAlone) {
    const AcceptingCoils simulated{coils::AcceptedCurrents{}};
    Result<coils::FieldCommander> commander = makeFieldCommander(CoilSettings{}, simulated);
    ASSERT_TRUE(commander.ok());
    EXPECT_EQ(commander->limits().max_abs_A, coils::CurrentLimits{}.max_abs_A);
    EXPECT_EQ(commander->encoding(), CurrentEncoding::Exact);
}

TEST(EffectiveCoilLimits, ALimitBelowTheWiresResolutionIsAnError) {
    coils::AcceptedCurrents accepted;
    accepted.encoding = CurrentEncoding::Milliamps;
    CoilSettings settings;
    settings.limits.max_abs_A[2] = 0.0004;  // 0.4 mA: 0 on an int32 mA wire
    Result<coils::FieldCommander> commander =
        makeFieldCommander(settings, AcceptingCoils(accepted));
    ASSERT_FALSE(commander.ok());
    EXPECT_NE(commander.error().message.find("resolution"), std::string::npos)
        << commander.error().message;
}

TEST(EffectiveCoilLimits, ALimitAboveTheCapFailsAtLoadNotAtRunTime) {
    const Result<PipelineSettings> above =
        settingsFromJson(R"({"coils": {"max_abs_A": [2, 2, 2, 2, 8, 2]}})");
    ASSERT_FALSE(above.ok());
    EXPECT_NE(above.error().message.find("max_abs_A"), std::string::npos) << above.error().message;
    // The settings' range check names the key, the value and the range, whose top is the cap.
    EXPECT_NE(above.error().message.find("max_abs_A[4] is 8"), std::string::npos)
        << above.error().message;
    EXPECT_NE(above.error().message.find("0.001 .. 5 A"), std::string::npos)
        << above.error().message;
    EXPECT_TRUE(settingsFromJson(R"({"coils": {"max_abs_A": [5, 5, 5, 5, 5, 5]}})").ok());
}

}  // namespace
}  // namespace microsteer::pipeline
