// The property of issue 18.2, checked on the bytes that go to the amplifier: for many random
// coil systems, limits (configured and the amplifier's HELLO, on and off the wire's grid) and
// requests, the FieldCommander's currents are encoded, the frame decoded as the amplifier
// decodes it, and then
//   - no wire value ever exceeds its limit (configured or HELLO), and
//   - the field of the wire currents points where the controller asked, to within the bound
//     that quantisation allows: each coil moves by less than one quantum q_k, so the field
//     error is at most sigma_max(M) * |q| and the angle at most asin(that / |field|).
// A last test runs the same check on round-to-nearest encoding (what v1 did before) and
// proves it would catch it.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "../coils_model/RandomCoils.h"
#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/FieldCommander.h"
#include "microsteer/coils/ProtocolV1.h"
#include "microsteer/coils/SerialTransferProtocol.h"

namespace microsteer::coils {
namespace {

using namespace std::chrono_literals;
using testing::angleBetween_rad;
using testing::randomField;
using testing::randomWellConditionedMatrix;

constexpr double kPi = 3.14159265358979323846;

// Encodes six currents as one command on the wire and decodes it as the amplifier does.
using WireRoundTrip = std::function<CoilCurrents_A(const CoilCurrents_A&)>;

CoilCurrents_A v1RoundTrip(const CoilCurrents_A& currents_A, std::int32_t (*toWire_mA)(double)) {
    v1::Milliamps6 mA{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        mA[k] = toWire_mA(currents_A[k]);
    const auto bytes = v1::encodeFrame(7, v1::MessageType::SetCurrents, v1::encodeCurrents(mA));
    v1::Decoder decoder;
    std::vector<v1::Frame> frames;
    decoder.feed(bytes, frames);
    EXPECT_EQ(frames.size(), 1u);
    const auto decoded = v1::decodeCurrents(frames.at(0).payload);
    CoilCurrents_A wire_A{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        wire_A[k] = v1::fromMilliamps(decoded.value()[k]);
    return wire_A;
}

const CoilCurrents_A kUnitFullScale{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};

CoilCurrents_A serialTransferRoundTrip(const CoilCurrents_A& currents_A) {
    const auto layout = serialtransfer::Layout::standard();
    const auto bytes = serialtransfer::encodePacket(
        0, serialtransfer::encodeCommandPayload(
               layout, serialtransfer::dutiesForCurrents(currents_A, kUnitFullScale)));
    serialtransfer::Decoder decoder;
    std::vector<serialtransfer::Packet> packets;
    decoder.feed(bytes, packets);
    EXPECT_EQ(packets.size(), 1u);
    const auto values = serialtransfer::decodeCommandPayload(layout, packets.at(0).payload);
    // Duties in the firmware's coil order; at a full scale of 1 A a duty is the current.
    CoilCurrents_A slots{};
    for (std::size_t k = 0; k < kCoilCount; ++k)
        slots[k] = values.value()[static_cast<std::size_t>(serialtransfer::Field::Coil1) + k];
    return serialtransfer::hostChannelsFromFirmwareOrder(slots);
}

// Log-uniform between lo and hi: limits from 1 mA (off the grid, e.g. 1.5 mA) up to the cap.
double logUniform(std::mt19937_64& rng, double lo, double hi) {
    std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
    return std::exp(u(rng));
}

struct Figures {
    long requests{0};
    long wire_values{0};
    long over_limit{0};
    long over_bound{0};
    double worst_over_limit_ratio{1.0};
    double worst_angle_deg{0.0};            // every request
    double worst_angle_10mA_deg{0.0};       // limits >= 10 mA
    double worst_angle_saturated_deg{0.0};  // limits >= 10 mA and the request was limited
    std::string first_failure;
};

// One random coil system: M, the configured limits, the amplifier's HELLO (v1 only), and
// `requests` random fields, each held long enough for the slew ramp to finish.
void checkSystem(std::mt19937_64& rng, CurrentEncoding encoding, const WireRoundTrip& wire,
                 int requests, Figures& f) {
    const ActuationMatrix_mT_per_A m = randomWellConditionedMatrix(rng);
    const double sigma_max = Eigen::JacobiSVD<ActuationMatrix_mT_per_A>(m).singularValues()(0);
    CurrentLimits configured;
    configured.max_slew_A_per_s = 50.0;
    CoilCurrents_A hello_A;
    hello_A.fill(AcceptedCurrents::kNoLimit);
    for (std::size_t k = 0; k < kCoilCount; ++k) {
        configured.max_abs_A[k] = logUniform(rng, 1.0e-3, CurrentLimits::kMaxAbsCap_A);
        if (encoding == CurrentEncoding::Milliamps) {
            // A HELLO is whole milliamperes; half the time below the configured limit.
            hello_A[k] = std::max(1.0, std::floor(logUniform(rng, 1.0, 5000.0))) / 1000.0;
        }
    }
    const CurrentLimits effective = configured.narrowedTo(hello_A);
    const auto model = ActuationModel::fromMatrix(m);
    ASSERT_TRUE(model.ok());
    FieldCommander commander(*model, effective, CameraToCoilFrame(0.0, false), encoding);
    const double smallest_limit =
        *std::min_element(effective.max_abs_A.begin(), effective.max_abs_A.end());
    for (int n = 0; n < requests; ++n) {
        const FieldVector_mT desired = randomField(rng);
        commander.command(desired, std::chrono::microseconds(rng() % 40000));
        const CommandedCurrents c = commander.command(desired, 10s);  // the ramp completes
        const CoilCurrents_A wire_A = wire(c.currents_A);
        ++f.requests;
        double quantum_sq = 0.0;
        for (std::size_t k = 0; k < kCoilCount; ++k) {
            ++f.wire_values;
            const double limit_A = std::min(configured.max_abs_A[k], hello_A[k]);
            if (std::abs(wire_A[k]) > limit_A) {
                ++f.over_limit;
                f.worst_over_limit_ratio =
                    std::max(f.worst_over_limit_ratio, std::abs(wire_A[k]) / limit_A);
                if (f.first_failure.empty()) {
                    f.first_failure = "coil " + std::to_string(k + 1) + ": " +
                                      std::to_string(wire_A[k]) + " A on the wire, limit " +
                                      std::to_string(limit_A) + " A";
                }
            }
            const double q = quantumAt_A(encoding, c.currents_A[k]);
            quantum_sq += q * q;
        }
        const Eigen::Vector3d want(desired.x, desired.y, desired.z);
        const Eigen::Vector3d got = m * testing::vec(wire_A);
        if (got.norm() == 0.0)
            continue;  // below one quantum: zero has no direction (and is safe)
        const double error_mT = sigma_max * std::sqrt(quantum_sq);
        const double bound_rad =
            got.norm() > 2.0 * error_mT ? std::asin(error_mT / (got.norm() - error_mT)) : kPi;
        const double angle_rad = angleBetween_rad(want, got);
        if (angle_rad > bound_rad + 1e-9) {
            ++f.over_bound;
            if (f.first_failure.empty()) {
                f.first_failure = "direction off by " + std::to_string(angle_rad * 180 / kPi) +
                                  " deg, bound " + std::to_string(bound_rad * 180 / kPi);
            }
        }
        const double angle_deg = angle_rad * 180.0 / kPi;
        f.worst_angle_deg = std::max(f.worst_angle_deg, angle_deg);
        if (smallest_limit >= 0.010) {
            f.worst_angle_10mA_deg = std::max(f.worst_angle_10mA_deg, angle_deg);
            if (c.limit_scale < 1.0)
                f.worst_angle_saturated_deg = std::max(f.worst_angle_saturated_deg, angle_deg);
        }
    }
}

Figures run(std::uint64_t seed, CurrentEncoding encoding, const WireRoundTrip& wire) {
    std::mt19937_64 rng(seed);
    Figures f;
    for (int system = 0; system < 400; ++system)
        checkSystem(rng, encoding, wire, 500, f);  // 200 000 requests
    std::printf(
        "[figures] %s: %ld requests, %ld wire values, %ld over their limit (worst %.3fx), %ld "
        "beyond the direction bound; worst direction error %.4f deg (all), %.4f deg (limits "
        ">= 10 mA), %.4f deg (limits >= 10 mA, request limited)\n",
        toString(encoding), f.requests, f.wire_values, f.over_limit, f.worst_over_limit_ratio,
        f.over_bound, f.worst_angle_deg, f.worst_angle_10mA_deg, f.worst_angle_saturated_deg);
    return f;
}

TEST(WireLimitProperty, V1NoMilliampereOnTheWireExceedsItsLimitAndTheFieldKeepsItsDirection) {
    const Figures f = run(18002, CurrentEncoding::Milliamps, [](const CoilCurrents_A& c) {
        return v1RoundTrip(c, v1::toMilliampsTowardZero);
    });
    EXPECT_EQ(f.requests, 200000);
    EXPECT_EQ(f.over_limit, 0) << f.first_failure;
    EXPECT_EQ(f.over_bound, 0) << f.first_failure;
}

TEST(WireLimitProperty, SerialTransferNoFloatOnTheWireExceedsItsLimitAndTheFieldKeepsItsDirection) {
    const Figures f = run(18003, CurrentEncoding::Float32, serialTransferRoundTrip);
    EXPECT_EQ(f.over_limit, 0) << f.first_failure;
    EXPECT_EQ(f.over_bound, 0) << f.first_failure;
    EXPECT_LT(f.worst_angle_deg, 1e-3);  // float32 quanta are ~1e-7 relative
}

// At the default limits (2 A per coil) a limited request has currents of hundreds of mA:
// one milliampere turns its field by little.
TEST(WireLimitProperty, AtTheDefaultLimitsALimitedFieldTurnsByHalfADegreeAtMost) {
    std::mt19937_64 rng(18004);
    double worst_deg = 0.0;
    for (int system = 0; system < 100; ++system) {
        const ActuationMatrix_mT_per_A m = randomWellConditionedMatrix(rng);
        FieldCommander commander(ActuationModel::fromMatrix(m).value(), CurrentLimits{},
                                 CameraToCoilFrame{}, CurrentEncoding::Milliamps);
        for (int n = 0; n < 200; ++n) {
            FieldVector_mT desired = randomField(rng);
            const double grow = 100.0 / std::sqrt(desired.x * desired.x + desired.y * desired.y +
                                                  desired.z * desired.z);
            desired = {desired.x * grow, desired.y * grow, desired.z * grow};  // 100 mT: limited
            const CommandedCurrents c = commander.command(desired, 10s);
            ASSERT_LT(c.limit_scale, 1.0);
            const CoilCurrents_A wire_A = v1RoundTrip(c.currents_A, v1::toMilliampsTowardZero);
            const Eigen::Vector3d want(desired.x, desired.y, desired.z);
            worst_deg =
                std::max(worst_deg, angleBetween_rad(want, m * testing::vec(wire_A)) * 180.0 / kPi);
        }
    }
    std::printf(
        "[figures] int32 mA at the default 2 A limits: worst direction error of a limited "
        "request %.4f deg\n",
        worst_deg);
    EXPECT_LT(worst_deg, 0.5);  // 0.20 deg measured
}

// The check is not vacuous: the old v1 encoding (limits and currents to the nearest mA, the
// commander not told about the wire) puts values above their limit on the wire.
TEST(WireLimitProperty, CheckCatchesRoundingToNearest) {
    const Figures f = run(18002, CurrentEncoding::Exact, [](const CoilCurrents_A& c) {
        return v1RoundTrip(c, v1::toNearestMilliamps);
    });
    EXPECT_GT(f.over_limit, 1000);
}

// The cases named in the issue, exactly.
TEST(WireLimitProperty, OneAndAHalfMilliampereLimitSendsOneMilliampere) {
    EXPECT_EQ(v1::toMilliampsTowardZero(0.0015), 1);
    EXPECT_EQ(v1::toMilliampsTowardZero(-0.0015), -1);
    EXPECT_EQ(v1::toMilliampsTowardZero(0.003), 3);  // k/1000 in doubles stays k mA
    CurrentLimits limits = CurrentLimits::uniform(0.0015, 20.0);
    FieldCommander commander(ActuationModel::idealHelmholtz(), limits, CameraToCoilFrame{},
                             CurrentEncoding::Milliamps);
    EXPECT_DOUBLE_EQ(commander.limits().max_abs_A[0], 0.001);
    const CommandedCurrents c = commander.command({1.0, 0.0, 0.0}, 10s);
    EXPECT_EQ(v1::toMilliampsTowardZero(c.currents_A[0]), 1);
}

TEST(WireLimitProperty, Float32OfALimitIsNeverAboveIt) {
    EXPECT_GT(static_cast<double>(static_cast<float>(1.1)), 1.1);  // the trap
    // +x 1.1 A is the firmware's coil2 (+X); -x -1.1 A its coil4 (-X) with the sign turned.
    const auto v =
        serialtransfer::dutiesForCurrents({1.1, -1.1, 0.0, 0.0, 0.0, 0.0}, kUnitFullScale);
    const auto coil2 = static_cast<std::size_t>(serialtransfer::Field::Coil2);
    const auto coil4 = static_cast<std::size_t>(serialtransfer::Field::Coil4);
    EXPECT_LE(static_cast<double>(v[coil2]), 1.1);
    EXPECT_LE(static_cast<double>(v[coil4]), 1.1);
    EXPECT_EQ(v[coil2], std::nextafter(static_cast<float>(1.1), 0.0f));
    EXPECT_EQ(v[coil4], std::nextafter(static_cast<float>(1.1), 0.0f));
}

}  // namespace
}  // namespace microsteer::coils
