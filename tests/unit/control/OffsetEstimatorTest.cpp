#include <gtest/gtest.h>

#include <cmath>

#include "KinematicSwimmer.h"
#include "microsteer/control/OffsetEstimator.h"
#include "microsteer/control/VelocityEstimator.h"

namespace microsteer::control {
namespace {

using testing::KinematicSwimmer;
using testing::SwimmerParams;

struct OpenLoopResult {
    double error_rad{0.0};
    double confidence{0.0};
};

// Open loop: the field is turned by 90 deg every 3 s (so the estimator sees settles and
// transients); the estimate is compared with the true alpha at the end.
OpenLoopResult runOpenLoop(double alpha_rad, double drift_rad_s, double duration_s, unsigned seed) {
    SwimmerParams p;
    p.alpha_rad = alpha_rad;
    p.alpha_drift_rad_s = drift_rad_s;
    KinematicSwimmer robot(p, {0.0, 0.0}, 0.3, seed);
    VelocityEstimator velocity(64);
    OffsetEstimator offset;
    const double dt = 1.0 / 30.0;
    for (double t = 0.0; t < duration_s; t += dt) {
        velocity.push(t, robot.measured());
        const VelocityEstimate v = velocity.adaptive(8.0, 4, 45);
        if (v.valid) {
            offset.addSample(v.start_time_s, v.end_time_s, v.velocity_um_s, v.heading_snr);
        }
        const double field_angle = kPi / 2 * std::floor(t / 3.0);
        const Vec2 dir = Vec2::fromAngle(field_angle);
        offset.noteField(t, dir, true);
        robot.advance(dt, {dir.x, dir.y, 0.0}, true);
    }
    return {wrapAngle_rad(offset.estimate_rad() - robot.alpha_rad()), offset.confidence()};
}

TEST(OffsetEstimator, ConvergesToAlphaOverTheWholeCircle) {
    double sum_sq = 0.0;
    for (int i = 0; i < 12; ++i) {
        const double alpha = wrapAngle_rad(degToRad(30.0 * i + 7.0));
        const OpenLoopResult r = runOpenLoop(alpha, 0.0, 12.0, 100 + i);
        // Over 100 seeds the error is 1.8 deg rms (rotational diffusion and Brownian
        // velocity noise, averaged over the 4 s window), at most 5.7 deg. 6 deg per trial and
        // 3 deg rms over the 12 still fail for a sign error, a transient let through (tens
        // of degrees) or a wrong window.
        EXPECT_LT(std::abs(radToDeg(r.error_rad)), 6.0) << "alpha " << radToDeg(alpha);
        EXPECT_GT(r.confidence, 0.8) << "alpha " << radToDeg(alpha);
        sum_sq += radToDeg(r.error_rad) * radToDeg(r.error_rad);
    }
    EXPECT_LT(std::sqrt(sum_sq / 12.0), 3.0);
}

TEST(OffsetEstimator, FollowsAnOffsetDriftingThirtyDegreesPerMinute) {
    for (int i = 0; i < 4; ++i) {
        const double alpha = degToRad(-170.0 + 90.0 * i);
        // 40 s at 30 deg/min: alpha moves by 20 deg in total. The 4 s window lags by about
        // 2 s x 0.5 deg/s = 1 deg on top of the 2 deg rms noise (100 seeds: max 5 deg). A
        // frozen estimate would be 20 deg off.
        const OpenLoopResult r = runOpenLoop(alpha, degToRad(30.0) / 60.0, 40.0, 200 + i);
        EXPECT_LT(std::abs(radToDeg(r.error_rad)), 6.0) << "alpha " << radToDeg(alpha);
    }
}

TEST(OffsetEstimator, ExcludesSamplesRightAfterABigFieldChange) {
    OffsetEstimatorSettings s;
    s.settle_s = 0.5;
    OffsetEstimator est(s);
    for (int k = 0; k <= 30; ++k) {
        est.noteField(k / 30.0, {1.0, 0.0}, true);
    }
    // Field on at t = 0: a window starting at 0.3 s is inside the settle time.
    EXPECT_FALSE(est.addSample(0.3, 0.6, {0.0, 8.0}, 20.0));
    // A window starting after the settle is used: B along +x, v along +y -> alpha = -90 deg.
    EXPECT_TRUE(est.addSample(0.55, 0.9, {0.0, 8.0}, 20.0));
    EXPECT_NEAR(est.estimate_rad(), -kPi / 2, 1e-9);
    // The field turns by 90 deg at 1.0 s: the settle starts again.
    est.noteField(1.0, {0.0, 1.0}, true);
    EXPECT_DOUBLE_EQ(est.lastFieldChange_s(), 1.0);
    EXPECT_FALSE(est.addSample(1.1, 1.4, {8.0, 0.0}, 20.0));
    // A small change (below the threshold) does not.
    est.noteField(1.1, Vec2::fromAngle(kPi / 2 + 0.05), true);
    EXPECT_DOUBLE_EQ(est.lastFieldChange_s(), 1.0);
    // Slow or noisy velocities are ignored.
    EXPECT_FALSE(est.addSample(2.0, 2.3, {0.5, 0.0}, 20.0));
    EXPECT_FALSE(est.addSample(2.0, 2.3, {8.0, 0.0}, 1.0));
}

TEST(OffsetEstimator, RejectsOutliersOnceConfident) {
    OffsetEstimator est;
    double t = 0.0;
    for (int k = 0; k < 60; ++k, t += 1.0 / 30.0) {
        est.noteField(t, {1.0, 0.0}, true);
        if (t > 0.6) {
            // v at -30 deg under B along +x: alpha = +30 deg.
            est.addSample(t - 0.3, t, LabVec_um::fromAngle(degToRad(-30.0), 8.0), 20.0);
        }
    }
    ASSERT_TRUE(est.hasEstimate());
    ASSERT_GT(est.confidence(), 0.5);
    const double before = est.estimate_rad();
    EXPECT_NEAR(radToDeg(before), 30.0, 1e-6);
    // A sample 120 deg away (e.g. a collision) is rejected and changes nothing.
    EXPECT_FALSE(est.addSample(t - 0.3, t, LabVec_um::fromAngle(degToRad(-150.0), 8.0), 20.0));
    EXPECT_DOUBLE_EQ(est.estimate_rad(), before);
}

}  // namespace
}  // namespace microsteer::control
