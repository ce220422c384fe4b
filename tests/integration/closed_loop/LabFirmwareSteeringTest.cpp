// Issue 17's done-when check: a steering run of the real pipeline (simulated microscope, the
// `serialtransfer` profile over the in-memory transport) seen by a decoder that acts as the
// lab's main_new_arduino firmware. The decoder is written here from the firmware's source
// (MaxSokolich/MicroRoboScopeFinal Arduino/main_new_arduino/main_new_arduino.ino) and the
// SerialTransfer framing, sharing no code with microsteer's encoder: its field from the coil
// slots must point where the host logged its field, within 2 degrees, and be zero on stop.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

#include "microsteer/coils/AmplifierDriver.h"
#include "microsteer/coils/InMemoryTransport.h"
#include "microsteer/pipeline/LockstepRunner.h"

namespace microsteer::pipeline {
namespace {

using namespace std::chrono_literals;
using Bytes = std::vector<std::uint8_t>;

constexpr double kFullScale_A = 4.0;

// CRC-8, poly 0x9B, bit by bit (the library uses a table of the same polynomial).
std::uint8_t crc8(const std::uint8_t* data, std::size_t n) {
    std::uint8_t crc = 0;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int b = 0; b < 8; ++b)
            crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x9B : crc << 1);
    }
    return crc;
}

// The firmware's side of the wire: packets in (its `action[17]`), six currents out every 20 ms.
class FirmwareUnderTest {
  public:
    struct Seen {
        std::array<float, 17> action{};
    };

    void onHostBytes(std::span<const std::uint8_t> bytes, coils::InMemoryLink& link) {
        const std::lock_guard lock(mutex_);
        pending_.insert(pending_.end(), bytes.begin(), bytes.end());
        parse();
        const auto now = std::chrono::steady_clock::now();
        if (now - last_status_ >= 20ms) {  // `millis() - lastSend >= 20`, line 767
            last_status_ = now;
            link.feed(statusPacket());
        }
    }
    std::size_t count() const {
        const std::lock_guard lock(mutex_);
        return seen_.size();
    }
    Seen latest() const {
        const std::lock_guard lock(mutex_);
        return seen_.back();
    }

  private:
    // 7E id overhead length payload[length] crc 81; unstuffing follows the chain of 0x7E
    // positions from the overhead byte (each stuffed byte is the distance to the next).
    void parse() {
        while (true) {
            while (!pending_.empty() && pending_.front() != 0x7E)
                pending_.erase(pending_.begin());
            if (pending_.size() < 4)
                return;
            const std::size_t length = pending_[3];
            if (pending_.size() < 6 + length)
                return;
            Bytes payload(pending_.begin() + 4, pending_.begin() + 4 + length);
            const bool good = length > 0 && crc8(payload.data(), length) == pending_[4 + length] &&
                              pending_[5 + length] == 0x81;
            if (!good) {
                pending_.erase(pending_.begin());
                continue;
            }
            for (std::size_t i = pending_[2]; i < length;) {
                const std::uint8_t next = payload[i];
                payload[i] = 0x7E;
                if (next == 0)
                    break;
                i += next;
            }
            pending_.erase(pending_.begin(), pending_.begin() + 6 + length);
            if (length == 68) {  // `float action[17]`, line 19
                Seen s;
                std::memcpy(s.action.data(), payload.data(), 68);
                duties_ = {s.action[11], s.action[12], s.action[13],
                           s.action[14], s.action[15], s.action[16]};
                seen_.push_back(s);
            }
        }
    }
    // The currents the coils carry: |duty| * full scale, signed by dirN (lines 771-776).
    Bytes statusPacket() const {
        Bytes payload(24);
        for (std::size_t k = 0; k < 6; ++k) {
            const float d = std::clamp(duties_[k], -1.0f, 1.0f);
            const float current = static_cast<float>(d * kFullScale_A);
            std::memcpy(payload.data() + 4 * k, &current, 4);
        }
        // Stuffing: overhead = index of the first 0x7E (0xFF if none); each 0x7E becomes the
        // distance to the next one, the last one 0.
        std::uint8_t overhead = 0xFF;
        std::size_t last = 0;
        bool any = false;
        for (std::size_t i = 0; i < payload.size(); ++i) {
            if (payload[i] != 0x7E)
                continue;
            if (any)
                payload[last] = static_cast<std::uint8_t>(i - last);
            else
                overhead = static_cast<std::uint8_t>(i);
            last = i;
            any = true;
        }
        if (any)
            payload[last] = 0;
        Bytes packet{0x7E, 0x00, overhead, 24};
        packet.insert(packet.end(), payload.begin(), payload.end());
        packet.push_back(crc8(payload.data(), payload.size()));
        packet.push_back(0x81);
        return packet;
    }

    mutable std::mutex mutex_;
    Bytes pending_;
    std::vector<Seen> seen_;
    std::array<float, 6> duties_{};
    std::chrono::steady_clock::time_point last_status_{};
};

// What main_new_arduino makes of a packet: any coil slot nonzero drives the coils directly
// (line 680), each duty constrained to [-1, 1] (line 339); coil1 +Y, coil2 +X, coil3 -Y,
// coil4 -X, coil5 +Z, coil6 -Z, a pair adding along its axis when its duties are opposite
// (its own uniform rule, lines 745-750: set1(By), set3(-By)).
// With `pwm`, each duty as the H-bridge really applies it: trunc(|duty| * 255) / 255 (line 342).
FieldVector_mT firmwareField(const FirmwareUnderTest::Seen& s, bool pwm = false) {
    std::array<double, 6> d{};
    for (std::size_t k = 0; k < 6; ++k) {
        d[k] = std::clamp(static_cast<double>(s.action[11 + k]), -1.0, 1.0);
        if (pwm)
            d[k] = std::copysign(std::trunc(std::abs(static_cast<float>(d[k])) * 255.0f), d[k]) /
                   255.0;
    }
    return FieldVector_mT{d[1] - d[3], d[0] - d[2], d[4] - d[5]};
}

double angleDeg(const FieldVector_mT& a, const FieldVector_mT& b) {
    const double dot = a.x * b.x + a.y * b.y + a.z * b.z;
    const double na = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
    const double nb = std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z);
    return std::acos(std::clamp(dot / (na * nb), -1.0, 1.0)) * 180.0 / M_PI;
}

// The amplifier on the wire, and the simulated world's coils so the robot really moves.
class TeeCoils final : public coils::CoilDriver {
  public:
    TeeCoils(std::unique_ptr<coils::CoilDriver> wire, std::unique_ptr<coils::CoilDriver> world)
        : wire_(std::move(wire)), world_(std::move(world)) {}
    ~TeeCoils() override { safeStop(); }
    // The wire's answer decides; the world's coils (simulated) arm at once with the request.
    void requestArm() override {
        wire_->requestArm();
        world_->requestArm();
    }
    coils::ArmProgress armProgress() const override { return wire_->armProgress(); }
    Result<void> apply(const CoilCurrents_A& c) override {
        if (Result<void> r = wire_->apply(c); !r)
            return r;
        return world_->apply(c);
    }
    void safeStop() noexcept override {
        wire_->safeStop();
        world_->safeStop();
    }
    coils::CoilStatus status() const override { return wire_->status(); }
    std::string describe() const override { return wire_->describe(); }
    coils::AcceptedCurrents acceptedCurrents() const override { return wire_->acceptedCurrents(); }

  private:
    std::unique_ptr<coils::CoilDriver> wire_;
    std::unique_ptr<coils::CoilDriver> world_;
};

// Waits until the firmware has taken three packets more than `before`: the first may be a
// keep-alive already under way when the step returned, the next ones carry the new command.
bool waitForPackets(const FirmwareUnderTest& fw, std::size_t before) {
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    while (fw.count() < before + 3) {
        if (std::chrono::steady_clock::now() > give_up)
            return false;
        std::this_thread::sleep_for(1ms);
    }
    return true;
}

// Waits (up to 5 s) until the firmware's latest packet commands a field at all.
bool waitForAField(const FirmwareUnderTest& fw) {
    const auto give_up = std::chrono::steady_clock::now() + 5s;
    for (;;) {
        const FieldVector_mT f = firmwareField(fw.latest());
        if (std::hypot(f.x, f.y, f.z) > 0.0)
            return true;
        if (std::chrono::steady_clock::now() > give_up)
            return false;
        std::this_thread::sleep_for(1ms);
    }
}

TEST(LabFirmwareSteering, TheFirmwaresCoilSlotsPointWhereTheHostsFieldPointsAndZeroOnStop) {
    PipelineSettings settings;
    settings.simulation.seed = 17;
    settings.simulation.distractor_count = 2;
    Result<Devices> devices = openDevices(settings);
    ASSERT_TRUE(devices.ok()) << devices.error().message;

    auto link = std::make_shared<coils::InMemoryLink>();
    auto firmware = std::make_shared<FirmwareUnderTest>();
    link->setPeer([firmware](std::span<const std::uint8_t> bytes, coils::InMemoryLink& l) {
        firmware->onHostBytes(bytes, l);
    });
    coils::AmplifierDriverOptions options;
    options.full_scale_A.fill(kFullScale_A);
    options.max_current_A = settings.coils.limits.max_abs_A;
    options.io_thread_priority = 0;
    auto driver = std::make_unique<coils::AmplifierDriver>(
        [link]() -> Result<std::unique_ptr<coils::ByteTransport>> {
            return std::unique_ptr<coils::ByteTransport>(
                std::make_unique<coils::InMemoryTransport>(link));
        },
        coils::WireProtocol::SerialTransfer, coils::serialtransfer::Layout::standard(), options,
        "in-memory main_new_arduino");
    ASSERT_TRUE(driver->waitConnected(5s).ok()) << driver->status().message;
    devices->coils = std::make_unique<TeeCoils>(std::move(driver), std::move(devices->coils));

    const ImageToLab image_to_lab = devices->image_to_lab;
    LockstepRunner runner(std::move(devices.value()), settings);
    ASSERT_TRUE(runner.step().ok());
    const LabVec_um start = runner.lastFrame()->ground_truth->particles.front().position_um;
    runner.post(SelectRobotAt{image_to_lab.toPixels(start), 20.0});
    runner.post(SetTarget{start + LabVec_um{-45.0, 40.0}});
    runner.post(Arm{});

    double worst_deg = 0.0;
    double worst_pwm_deg = 0.0;  // a figure only: the 8-bit PWM's own resolution
    int compared = 0;
    for (int i = 0; i < 150; ++i) {
        if (i == 50)
            runner.post(SetTarget{start + LabVec_um{40.0, -20.0}});
        if (i == 100)
            runner.post(SetTarget{start + LabVec_um{0.0, 50.0}});
        const std::size_t before = firmware->count();
        ASSERT_TRUE(runner.step().ok());
        ASSERT_TRUE(waitForPackets(*firmware, before));
        const TelemetrySample& t = runner.telemetry();
        const FieldVector_mT host = t.field_commanded_mT;
        if (!t.field_on || std::hypot(host.x, host.y, host.z) == 0.0)
            continue;
        // On a loaded machine the three packets can all be keep-alives of the command before
        // (the I/O thread picks the new one up on its next pass): wait for a packet that
        // carries a field. A wrong slot mapping still fails the angle below.
        const bool carries_field = waitForAField(*firmware);
        const FirmwareUnderTest::Seen packet = firmware->latest();
        const FieldVector_mT seen = firmwareField(packet);
        ASSERT_TRUE(carries_field) << "frame " << i << ": the firmware's slots stayed at zero";
        const double deg = angleDeg(seen, host);
        worst_deg = std::max(worst_deg, deg);
        worst_pwm_deg = std::max(worst_pwm_deg, angleDeg(firmwareField(packet, true), host));
        ++compared;
        EXPECT_LE(deg, 2.0) << "frame " << i << ": host (" << host.x << ", " << host.y << ", "
                            << host.z << ") mT, firmware (" << seen.x << ", " << seen.y << ", "
                            << seen.z << ")";
    }
    EXPECT_GT(compared, 100) << "the field was on in too few frames to compare";
    std::printf(
        "[figures] worst angle between the firmware's field and the host's: %.6f deg "
        "over %d frames\n",
        worst_deg, compared);
    std::printf("[figures] the same after the firmware's 8-bit PWM: %.3f deg\n", worst_pwm_deg);

    const std::size_t before = firmware->count();
    runner.devices().coils->safeStop();
    ASSERT_TRUE(waitForPackets(*firmware, before));
    const FirmwareUnderTest::Seen stopped = firmware->latest();
    for (std::size_t k = 0; k < 17; ++k)
        EXPECT_EQ(stopped.action[k], 0.0f) << "slot " << k << " after the stop";
}

}  // namespace
}  // namespace microsteer::pipeline
