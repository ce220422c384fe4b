// The SerialTransfer profiles render a rotating field in the lab firmware's own rolling slots:
// AmplifierDriver::applyWaveform against the real microsteer-amp-emulator (running the port of
// the firmware's loop()) over a real pseudo-terminal. The emulator logs every command whose slots
// changed and its six coil outputs every 2 ms; from those the field the coils make, turned back
// into the lab frame (a rotated, mirrored camera), must be the commanded rotating field all
// round a turn (up to the board's own phase, turning the same way); one command per waveform,
// however many turns; a stop puts zeros in every slot; a field the firmware cannot render is
// refused with the reason. No assertion on the host's timing: the emulator's clock is used.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "microsteer/coils/FieldCommander.h"
#include "microsteer/coils/OpenAmplifier.h"
#include "microsteer/core/Angles.h"
#include "support/ChildProcess.h"

namespace {

using namespace std::chrono_literals;
using namespace microsteer;
using namespace microsteer::coils;
using microsteer::testing::ChildProcess;
using microsteer::testing::logTime;

struct Profile {
    WireProtocol protocol;
    const char* name;
    double full_scale_A;
    double limit_A;
    double amplitude_mT;  // main2 can only play its full scale: ask more, the limit gives it
};

CoilCurrents_A filled(double v) {
    CoilCurrents_A c{};
    c.fill(v);
    return c;
}

struct Rig {
    std::unique_ptr<ChildProcess> emulator;
    std::unique_ptr<AmplifierDriver> driver;
};

Rig start(const Profile& p, const std::vector<std::string>& faults = {}) {
    Rig r;
    std::ostringstream fs;
    fs << p.full_scale_A;
    std::vector<std::string> args{"--protocol",  p.name, "--full-scale-A", fs.str(),
                                  "--log-slots", "yes",  "--log-coils-ms", "2",
                                  "--noise",     "0"};
    args.insert(args.end(), faults.begin(), faults.end());
    r.emulator = std::make_unique<ChildProcess>(MICROSTEER_EMULATOR_EXE, args);
    if (!r.emulator->waitForLine("/dev/", 10s))
        return r;
    AmplifierSpec spec;
    spec.device = "tty:" + r.emulator->lines().front();
    spec.protocol = p.protocol;
    spec.connect_timeout = 10s;  // generous: the machine is shared
    spec.options.command_lifetime = 5s;
    spec.options.full_scale_A = filled(p.full_scale_A);
    spec.options.max_current_A = filled(p.limit_A);
    auto d = openAmplifierDriver(spec);
    EXPECT_TRUE(d.ok()) << (d.ok() ? "" : d.error().message);
    if (d.ok())
        r.driver = std::move(d.value());
    // The connection's command of zeros reached the board (main2 connects without a reply).
    EXPECT_TRUE(r.emulator->waitForLine("slots:", 5s));
    return r;
}

std::vector<double> numbersAfter(const std::string& line, std::string_view tag) {
    std::vector<double> v;
    const auto at = line.find(tag);
    if (at == std::string::npos)
        return v;
    std::istringstream in(line.substr(at + tag.size()));
    for (double x; in >> x;)
        v.push_back(x);
    return v;
}

std::vector<std::string> linesWith(const ChildProcess& p, std::string_view tag, std::size_t from,
                                   std::size_t to) {
    const std::vector<std::string> all = p.lines();
    std::vector<std::string> out;
    for (std::size_t i = from; i < std::min(to, all.size()); ++i) {
        if (all[i].find(tag) != std::string::npos)
            out.push_back(all[i]);
    }
    return out;
}

double angleBetween_deg(const FieldVector_mT& a, const FieldVector_mT& b) {
    const double dot = a.x * b.x + a.y * b.y + a.z * b.z;
    const double cx = a.y * b.z - a.z * b.y, cy = a.z * b.x - a.x * b.z, cz = a.x * b.y - a.y * b.x;
    return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot) * 180.0 / kPi;
}

// Refreshes `w` every 33 ms, as a loop at 30 fps would, for `duration`.
void refresh(AmplifierDriver& d, const CoilWaveform_A& w, std::chrono::milliseconds duration) {
    const auto until = std::chrono::steady_clock::now() + duration;
    while (std::chrono::steady_clock::now() < until) {
        EXPECT_TRUE(d.applyWaveform(w).ok());
        std::this_thread::sleep_for(33ms);
    }
}

class RollingSlotsPty : public ::testing::TestWithParam<Profile> {};

TEST_P(RollingSlotsPty, TheFirmwareTurnsTheCommandedFieldFromOneCommand) {
    const Profile p = GetParam();
    Rig rig = start(p);
    ASSERT_NE(rig.driver, nullptr);
    AmplifierDriver& d = *rig.driver;
    ChildProcess& emu = *rig.emulator;
    ASSERT_TRUE(d.arm().ok()) << d.status().message;

    const ActuationModel model = ActuationModel::idealHelmholtz(0.5);
    const CameraToCoilFrame frame(30.0, true);  // turned and mirrored: the sense flips
    FieldCommander commander(model, CurrentLimits{}.narrowedTo(d.acceptedCurrents().max_abs_A),
                             frame, d.acceptedCurrents().encoding);
    const double f_Hz = 2.0;
    const RotatingFieldWaveform w{p.amplitude_mT, f_Hz, 40.0 * kPi / 180.0, kPi / 2.0, kPi / 2.0};
    const CoilWaveform_A terms = commander.commandWaveform(w, 0.0).waveform;
    ASSERT_TRUE(d.rendersWaveforms());
    ASSERT_TRUE(d.canRender(terms));

    const std::size_t before = emu.lineCount();
    refresh(d, terms, 600ms);  // the first turn (0.5 s) and the slew from zero
    const std::size_t after_one = emu.lineCount();
    refresh(d, terms, 1000ms);  // two more turns of the same waveform
    std::this_thread::sleep_for(100ms);
    const std::size_t after_three = emu.lineCount();

    // One command per waveform, not a staircase: the slots changed once, then never again.
    const std::vector<std::string> changes = linesWith(emu, "slots:", before, after_one);
    ASSERT_EQ(changes.size(), 1u);
    EXPECT_EQ(linesWith(emu, "slots:", after_one, after_three).size(), 0u);
    const std::vector<double> slots = numbersAfter(changes.front(), "slots:");
    const bool main_new = p.protocol == WireProtocol::SerialTransfer;
    ASSERT_EQ(slots.size(), main_new ? 17u : 10u);
    EXPECT_NEAR(std::abs(slots[main_new ? 6 : 5]), f_Hz, 1e-6);  // f, the firmware's
    if (main_new) {
        EXPECT_GT(slots[0], 0.0);  // amplitude
        for (std::size_t k = 11; k < 17; ++k)
            EXPECT_EQ(slots[k], 0.0) << "coil slot " << k;  // field mode
    }

    // The field the coils make over the last two turns, against the commanded one at the
    // board's phase: fitted on the first sample, then advancing at f on the emulator's clock.
    const auto asked = [&](double phase) { return frame.toLab(model.fieldFor(terms.at(phase))); };
    double t0 = 0.0, phase0 = 0.0, worst_deg = 0.0, last_t = 0.0;
    int samples = 0;
    for (const std::string& line : linesWith(emu, "coil outputs A:", after_one, after_three)) {
        const std::vector<double> i = numbersAfter(line, "coil outputs A:");
        const std::optional<double> t = logTime(line);
        ASSERT_EQ(i.size(), 6u);
        ASSERT_TRUE(t);
        CoilCurrents_A currents{};
        std::copy(i.begin(), i.end(), currents.begin());
        const FieldVector_mT lab = frame.toLab(model.fieldFor(currents));
        if (samples == 0) {
            t0 = *t;
            double best = 1e9;
            for (int n = 0; n < 36000; ++n) {
                const double a = angleBetween_deg(asked(2.0 * kPi * n / 36000.0), lab);
                if (a < best) {
                    best = a;
                    phase0 = 2.0 * kPi * n / 36000.0;
                }
            }
        }
        const double expected_phase = phase0 + 2.0 * kPi * f_Hz * (*t - t0);
        worst_deg = std::max(worst_deg, angleBetween_deg(asked(expected_phase), lab));
        last_t = *t;
        ++samples;
    }
    EXPECT_GE(last_t - t0, 1.0 / f_Hz) << "at least a whole turn sampled";
    EXPECT_GE(samples, 100);
    EXPECT_LT(worst_deg, 2.0);
    std::printf("[figures] %s: %d samples over %.3f s, worst direction error %.3f deg\n", p.name,
                samples, last_t - t0, worst_deg);

    // A stop: zeros in every slot (field, rolling and coil slots), and the coils at zero.
    const std::size_t before_stop = emu.lineCount();
    d.safeStop();
    ASSERT_TRUE(emu.waitForLine("slots:", 5s, before_stop));
    std::this_thread::sleep_for(200ms);
    const std::vector<std::string> stop = linesWith(emu, "slots:", before_stop, emu.lineCount());
    ASSERT_EQ(stop.size(), 1u);
    for (const double v : numbersAfter(stop.front(), "slots:"))
        EXPECT_EQ(v, 0.0);
    const std::vector<std::string> outputs =
        linesWith(emu, "coil outputs A:", before_stop, emu.lineCount());
    ASSERT_FALSE(outputs.empty());
    for (const double a : numbersAfter(outputs.back(), "coil outputs A:"))
        EXPECT_EQ(a, 0.0);
    EXPECT_FALSE(d.status().armed);
}

INSTANTIATE_TEST_SUITE_P(
    BothProfiles, RollingSlotsPty,
    ::testing::Values(Profile{WireProtocol::SerialTransfer, "serialtransfer", 5.0, 2.0, 1.9},
                      Profile{WireProtocol::SerialTransferMain2, "serialtransfer-main2", 2.0, 2.0,
                              3.0}),
    [](const auto& info) {
        return info.param.protocol == WireProtocol::SerialTransfer ? "MainNewArduino" : "Main2";
    });

// Per-axis gains that differ: one firmware amplitude cannot give a circle in mT, so the driver
// refuses that waveform with the reason and the caller samples it (apply() goes on working).
TEST(RollingSlotsPtyFallback, AnEllipseInDutiesIsRefusedAndSampledInstead) {
    Rig rig = start(Profile{WireProtocol::SerialTransfer, "serialtransfer", 5.0, 2.0, 1.5});
    ASSERT_NE(rig.driver, nullptr);
    AmplifierDriver& d = *rig.driver;
    ASSERT_TRUE(d.arm().ok()) << d.status().message;
    ActuationMatrix_mT_per_A m = ActuationMatrix_mT_per_A::Zero();
    m(0, 0) = m(0, 1) = 0.5;
    m(1, 2) = m(1, 3) = 0.4;
    m(2, 4) = m(2, 5) = 0.5;
    FieldCommander commander(ActuationModel::fromMatrix(m, "test").value(),
                             CurrentLimits{}.narrowedTo(d.acceptedCurrents().max_abs_A),
                             CameraToCoilFrame{}, d.acceptedCurrents().encoding);
    const RotatingFieldWaveform w{1.5, 2.0, 30.0 * kPi / 180.0, kPi / 2.0, kPi / 2.0};
    const coils::CommandedWaveform cw = commander.commandWaveform(w, 0.0);
    EXPECT_TRUE(d.rendersWaveforms());
    EXPECT_FALSE(d.canRender(cw.waveform));
    const Result<void> r = d.applyWaveform(cw.waveform);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("ellipse"), std::string::npos) << r.error().message;
    const std::size_t before = rig.emulator->lineCount();
    EXPECT_TRUE(d.apply(cw.now.currents_A).ok());  // the sampled path
    ASSERT_TRUE(rig.emulator->waitForLine("slots:", 5s, before));
    const std::vector<std::string> sent =
        linesWith(*rig.emulator, "slots:", before, rig.emulator->lineCount());
    const std::vector<double> slots = numbersAfter(sent.front(), "slots:");
    ASSERT_EQ(slots.size(), 17u);
    EXPECT_EQ(slots[6], 0.0);  // no rolling field: the coil slots carry it
    d.safeStop();
}

// main_new's status stream is checked against the rolling field at the phase its six readings
// show: a coil that stops carrying current while the firmware turns the field is found, and
// not before (the emulator's clock dates the fault and the stop).
TEST(RollingSlotsPtyCheck, AnOpenCoilIsFoundWhileTheFirmwareRolls) {
    constexpr double kOpenAt_s = 3.0;  // on the emulator's clock, from its start
    Rig rig = start(Profile{WireProtocol::SerialTransfer, "serialtransfer", 5.0, 2.0, 1.9},
                    {"--open-coil-at", "3.0"});
    ASSERT_NE(rig.driver, nullptr);
    AmplifierDriver& d = *rig.driver;
    ASSERT_TRUE(d.arm().ok()) << d.status().message;
    FieldCommander commander(ActuationModel::idealHelmholtz(0.5),
                             CurrentLimits{}.narrowedTo(d.acceptedCurrents().max_abs_A),
                             CameraToCoilFrame{}, d.acceptedCurrents().encoding);
    const RotatingFieldWaveform w{1.9, 2.0, kPi / 2.0, kPi / 2.0, kPi / 2.0};  // x and z turn
    const CoilWaveform_A terms = commander.commandWaveform(w, 0.0).waveform;
    ASSERT_TRUE(d.canRender(terms));
    const std::size_t before = rig.emulator->lineCount();
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    while (d.status().armed && std::chrono::steady_clock::now() < deadline) {
        (void)d.applyWaveform(terms);
        std::this_thread::sleep_for(33ms);
    }
    const CoilStatus s = d.status();
    ASSERT_FALSE(s.armed);
    EXPECT_NE(s.fault_flags & static_cast<std::uint32_t>(CoilFault::OpenOrShortedCoil), 0u)
        << s.message;
    // The rolling command, then the stop's zeros: dated after the coil opened.
    ASSERT_TRUE(rig.emulator->waitForLine("slots: 0 0 0 0 0 0 0", 5s, before));
    const std::vector<std::string> changes =
        linesWith(*rig.emulator, "slots:", before, rig.emulator->lineCount());
    ASSERT_EQ(changes.size(), 2u);
    const std::optional<double> stopped_at = logTime(changes.back());
    ASSERT_TRUE(stopped_at);
    EXPECT_GT(*stopped_at, kOpenAt_s) << "a false alarm before the coil opened";
}

}  // namespace
