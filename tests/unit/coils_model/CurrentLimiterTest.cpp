#include "microsteer/coils/CurrentLimiter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "RandomCoils.h"
#include "microsteer/coils/ActuationModel.h"

namespace microsteer::coils {
namespace {

using testing::angleBetween_rad;
using testing::randomField;
using testing::randomWellConditionedMatrix;
using testing::vec;

// Direction error allowed after limiting. Scaling by one factor keeps the direction exactly
// up to rounding (~1e-16 rad); clipping even one coil by 1 % turns the field by ~1e-3 rad.
constexpr double kMaxAngleError_rad = 1e-9;

using Limit = std::function<LimitedCurrents(const CoilCurrents_A&)>;

// Every property a limiter must have for one request; returns the violations (empty if none).
std::string violations(const ActuationMatrix_mT_per_A& m, const CoilCurrents_A& max_abs_A,
                       const CoilCurrents_A& requested, const LimitedCurrents& got) {
    std::ostringstream v;
    for (std::size_t k = 0; k < kCoilCount; ++k)
        if (!(std::abs(got.currents_A[k]) <= max_abs_A[k]))
            v << "coil " << k << " at " << got.currents_A[k] << " A beyond " << max_abs_A[k]
              << " A; ";
    if (!(got.scale <= 1.0) || !(got.scale >= 0.0))
        v << "scale " << got.scale << " outside [0,1]; ";
    const Eigen::Vector3d b_req = m * vec(requested);
    const Eigen::Vector3d b_got = m * vec(got.currents_A);
    if (b_got.norm() > b_req.norm() * (1.0 + 1e-12))
        v << "field grew from " << b_req.norm() << " to " << b_got.norm() << " mT; ";
    if (b_got.norm() > 0.0 && angleBetween_rad(b_req, b_got) > kMaxAngleError_rad)
        v << "field turned by " << angleBetween_rad(b_req, b_got) << " rad; ";
    double worst = 0.0;  // largest |i_k| / limit_k of the request
    for (std::size_t k = 0; k < kCoilCount; ++k)
        worst = std::max(worst, std::abs(requested[k]) / max_abs_A[k]);
    if (worst <= 1.0) {
        if (got.limited || got.currents_A != requested)
            v << "a request within limits changed; ";
    } else {
        // Tight: the limiting coil ends at its limit; scaling further down wastes field.
        double reached = 0.0;
        for (std::size_t k = 0; k < kCoilCount; ++k)
            reached = std::max(reached, std::abs(got.currents_A[k]) / max_abs_A[k]);
        if (reached < 1.0 - 1e-12)
            v << "scaled down too far (" << reached << " of the limit); ";
        if (!got.limited)
            v << "limited not reported; ";
        if (std::abs(got.scale - 1.0 / worst) > 1e-12)
            v << "scale " << got.scale << " != " << 1.0 / worst << "; ";
    }
    return v.str();
}

struct Case {
    ActuationMatrix_mT_per_A m;
    CoilCurrents_A max_abs_A;
    CoilCurrents_A requested;
};

// Random matrices, random per-coil limits (0.1 .. 5 A) and fields over five decades.
std::vector<Case> randomCases(std::uint64_t seed, int count) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> limit(0.1, 5.0);
    std::vector<Case> cases;
    for (int n = 0; n < count; ++n) {
        Case c;
        c.m = randomWellConditionedMatrix(rng);
        for (double& l : c.max_abs_A)
            l = limit(rng);
        c.requested = ActuationModel::fromMatrix(c.m)->currentsFor(randomField(rng));
        cases.push_back(c);
    }
    return cases;
}

TEST(CurrentLimiter, PropertiesHoldForRandomRequestsMatricesAndLimits) {
    int limited = 0;
    for (const Case& c : randomCases(42, 20000)) {
        const CurrentLimiter limiter(c.max_abs_A);
        const LimitedCurrents got = limiter.limit(c.requested);
        limited += got.limited ? 1 : 0;
        ASSERT_EQ(violations(c.m, c.max_abs_A, c.requested, got), "");
    }
    // The field range is chosen so both branches are exercised many times.
    EXPECT_GT(limited, 2000);
    EXPECT_LT(limited, 18000);
}

// The property check above must catch the known ways to get saturation wrong; if it did not,
// the test above could pass with a broken limiter.
TEST(CurrentLimiter, PropertyCheckCatchesBrokenLimiters) {
    const auto brokenCount =
        [](const std::function<LimitedCurrents(const CoilCurrents_A&, const CoilCurrents_A&)>& f) {
            int broken = 0;
            for (const Case& c : randomCases(43, 2000))
                broken +=
                    violations(c.m, c.max_abs_A, c.requested, f(c.requested, c.max_abs_A)).empty()
                        ? 0
                        : 1;
            return broken;
        };
    // mag_manip's lesson: |i|/limit instead of limit/|i| scales an over-limit request up.
    const int inverted = brokenCount([](const CoilCurrents_A& req, const CoilCurrents_A& lim) {
        double worst = 0.0;
        for (std::size_t k = 0; k < kCoilCount; ++k)
            worst = std::max(worst, std::abs(req[k]) / lim[k]);
        LimitedCurrents out{req, 1.0, false};
        if (worst > 1.0) {
            out.scale = worst;
            for (double& i : out.currents_A)
                i *= worst;
            out.limited = true;
        }
        return out;
    });
    // Per-coil clipping keeps every coil in range but turns the field.
    const int clipped = brokenCount([](const CoilCurrents_A& req, const CoilCurrents_A& lim) {
        LimitedCurrents out{req, 1.0, false};
        for (std::size_t k = 0; k < kCoilCount; ++k) {
            out.currents_A[k] = std::clamp(req[k], -lim[k], lim[k]);
            out.limited = out.limited || out.currents_A[k] != req[k];
        }
        return out;
    });
    // Scaling every request to the limit (also ones within it) scales small requests up.
    const int always = brokenCount([](const CoilCurrents_A& req, const CoilCurrents_A& lim) {
        double worst = 0.0;
        for (std::size_t k = 0; k < kCoilCount; ++k)
            worst = std::max(worst, std::abs(req[k]) / lim[k]);
        LimitedCurrents out{req, 1.0 / worst, true};
        for (double& i : out.currents_A)
            i /= worst;
        return out;
    });
    EXPECT_GT(inverted, 100);
    EXPECT_GT(clipped, 100);
    EXPECT_GT(always, 100);
}

TEST(CurrentLimiter, ScalesTheWholeVectorByTheWorstCoil) {
    const CurrentLimiter limiter(CoilCurrents_A{2.0, 2.0, 1.0, 1.0, 2.0, 2.0});
    const LimitedCurrents got = limiter.limit(CoilCurrents_A{1.0, 1.0, 4.0, 4.0, -0.5, 0.0});
    EXPECT_TRUE(got.limited);
    EXPECT_DOUBLE_EQ(got.scale, 0.25);  // coil 2: 1 A / 4 A
    const CoilCurrents_A expected{0.25, 0.25, 1.0, 1.0, -0.125, 0.0};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        EXPECT_DOUBLE_EQ(got.currents_A[k], expected[k]);
}

TEST(CurrentLimiter, NonFiniteRequestGivesZero) {
    const CurrentLimiter limiter(CoilCurrents_A{2.0, 2.0, 2.0, 2.0, 2.0, 2.0});
    for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
        const LimitedCurrents got = limiter.limit(CoilCurrents_A{0.1, bad, 0.0, 0.0, 0.0, 0.0});
        EXPECT_EQ(got.currents_A, CoilCurrents_A{});
        EXPECT_EQ(got.scale, 0.0);
        EXPECT_TRUE(got.limited);
    }
}

TEST(CurrentLimiter, RejectsInvalidLimits) {
    EXPECT_THROW(CurrentLimiter(CoilCurrents_A{2, 2, 0, 2, 2, 2}), std::invalid_argument);
    EXPECT_THROW(CurrentLimiter(CoilCurrents_A{2, 2, 2, -1, 2, 2}), std::invalid_argument);
    EXPECT_THROW(CurrentLimiter(CoilCurrents_A{2, 2, 2, 2, std::nan(""), 2}),
                 std::invalid_argument);
}

}  // namespace
}  // namespace microsteer::coils
