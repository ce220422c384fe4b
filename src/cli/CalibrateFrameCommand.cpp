// calibrate-frame: finds the camera-to-coil frame (rotation and mirror) from the selected
// robot's motion under the field in a few headings, and writes it into a settings file.

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <thread>

#include <unistd.h>

#include "ArgParser.h"
#include "Commands.h"
#include "FaultReport.h"
#include "PostCommand.h"
#include "ProgressLine.h"
#include "SessionOptions.h"
#include "SignalWatch.h"
#include "microsteer/core/Angles.h"
#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LockstepRunner.h"
#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/pipeline/StartupTracking.h"

namespace microsteer::cli {

namespace {

struct Plan {
    std::optional<PixelVec> select_px;  // unset: nearest the centre of the first frame
    pipeline::FrameCalibrationSettings calibration;
    std::string out;
};

// What one poll of a running loop tells the watcher.
struct Seen {
    std::optional<pipeline::FrameCalibrationStatus> calibration;
    std::optional<pipeline::LoopFault> fault;
    std::string message;
    const camera::Frame* frame{nullptr};
};

struct Outcome {
    std::optional<pipeline::FrameCalibrationStatus> calibration;
    std::optional<pipeline::LoopFault> fault;
    std::string ended;                       // why it ended early, for people
    std::optional<double> truth_offset_rad;  // the simulated robot's, as the camera sees it
};

double deg(double rad) {
    return radToDeg(wrapAngle_rad(rad));
}

// Posts the selection, Arm and the calibration; then polls `look` until the calibration ends.
template <class Loop, class Step>
Outcome calibrate(Loop& loop, PixelVec select_px, const Plan& plan, SignalWatch& signals, Step step,
                  std::ostream& err) {
    Outcome outcome;
    for (pipeline::LoopCommand c :
         {pipeline::LoopCommand{pipeline::SelectRobotAt{select_px}},
          pipeline::LoopCommand{pipeline::Arm{}},
          pipeline::LoopCommand{pipeline::CalibrateFrame{plan.calibration}}}) {
        if (Result<void> posted = postCommand(loop, std::move(c)); !posted) {
            outcome.ended = posted.error().message;
            return outcome;
        }
    }
    ProgressLine progress(err, "calibrate-frame: headings",
                          static_cast<std::uint64_t>(plan.calibration.headings),
                          ProgressLine::isTerminal(STDERR_FILENO));
    const double per_heading_s = plan.calibration.settle_s + plan.calibration.measure_s;
    const double limit_s = 2.0 * per_heading_s * plan.calibration.headings + 10.0;
    const SteadyTime start = SteadyClock::now();
    int shown = 0;
    std::optional<double> first_t;
    while (true) {
        if (signals.pending() != 0) {
            outcome.ended = "interrupted";
            return outcome;
        }
        Result<Seen> seen = step();
        if (!seen) {
            outcome.ended = "the source ended or failed: " + seen.error().message;
            return outcome;
        }
        if (seen->frame) {
            first_t = first_t.value_or(seen->frame->source_time_s);
            if (seen->frame->ground_truth && !seen->frame->ground_truth->particles.empty())
                outcome.truth_offset_rad =
                    seen->frame->ground_truth->particles.front().moment_offset_rad;
        }
        outcome.calibration = seen->calibration;
        outcome.fault = seen->fault;
        if (seen->fault)
            return outcome;
        if (seen->calibration) {
            for (; shown < static_cast<int>(seen->calibration->samples.size()); ++shown)
                progress.advance();
            if (!seen->calibration->running)
                return outcome;
        } else if (!seen->message.empty()) {
            outcome.ended = seen->message;  // refused at the start (no robot selected)
            return outcome;
        }
        const double elapsed = seen->frame && first_t ? seen->frame->source_time_s - *first_t
                                                      : toSeconds(SteadyClock::now() - start);
        if (elapsed > limit_s) {
            outcome.ended = "no result within " + std::to_string(int(limit_s)) + " s";
            return outcome;
        }
    }
}

Outcome calibrateLockstep(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                          const Plan& plan, SignalWatch& signals, std::ostream& err) {
    pipeline::LockstepRunner runner(std::move(devices), settings);
    if (Result<void> first = runner.step(); !first) {
        Outcome o;
        o.ended = "no first frame: " + first.error().message;
        return o;
    }
    const cv::Size size = runner.lastFrame()->image.size();
    const PixelVec centre{(size.width - 1) / 2.0, (size.height - 1) / 2.0};
    return calibrate(
        runner, plan.select_px.value_or(centre), plan, signals,
        [&]() -> Result<Seen> {
            if (Result<void> r = runner.step(); !r && !runner.core().fault())
                return r.error();
            return Seen{runner.core().frameCalibration(), runner.core().fault(),
                        runner.core().message(), runner.lastFrame()};
        },
        err);
}

Outcome calibrateThreaded(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                          const Plan& plan, SignalWatch& signals, std::ostream& err) {
    const cv::Size size =
        devices.first_frame ? devices.first_frame->image.size()
                            : cv::Size(settings.simulation.width_px, settings.simulation.height_px);
    pipeline::ClosedLoop loop(std::move(devices), settings);
    loop.start();
    std::shared_ptr<const pipeline::LoopSnapshot> last;
    const PixelVec centre{(size.width - 1) / 2.0, (size.height - 1) / 2.0};
    Outcome outcome = calibrate(
        loop, plan.select_px.value_or(centre), plan, signals,
        [&]() -> Result<Seen> {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            last = loop.latestSnapshot();
            if (!last)
                return Seen{};
            if (last->loop_ended && !last->fault)
                return makeError(ErrorCategory::EndOfStream, last->message);
            return Seen{last->frame_calibration, last->fault,
                        last->frame_calibration ? std::string() : last->message, last->frame.get()};
        },
        err);
    loop.stop();
    return outcome;
}

void printFit(std::ostream& out, const pipeline::FrameCalibrationStatus& status,
              const pipeline::PipelineSettings& settings, std::optional<double> truth_offset_rad) {
    out << std::fixed << std::setprecision(1) << "  field heading (coil axes) -> motion (image "
        << "axes, y up), deg:\n";
    for (const coils::FrameSample& s : status.samples)
        out << "    " << std::setw(7) << deg(s.field_heading_coil_rad) << " -> " << std::setw(7)
            << deg(s.motion_heading_lab_rad) << "\n";
    if (!status.fit)
        return;
    const coils::CameraFrameFit& fit = *status.fit;
    out << "  frame: rotation " << fit.frame.rotation_deg() << " deg +- " << std::setprecision(2)
        << fit.rotation_sigma_deg << ", " << (fit.frame.mirrored() ? "mirrored" : "not mirrored")
        << "\n"
        << "  residual " << fit.residual_rms_deg << " deg RMS; the other handedness "
        << fit.other_residual_rms_deg << " deg RMS\n"
        << "  " << fit.verdict << "\n"
        << "  (the rotation includes the robot's own angle between its moment and its motion; "
           "the controller's offset estimate corrects what remains)\n";
    if (truth_offset_rad && settings.source.spec == "sim") {
        // The camera's ground truth reverses the offset's sign behind a mirror.
        const sim::SimulationSettings& sim = settings.simulation;
        const double alpha_deg =
            radToDeg(sim.camera_mirror ? -*truth_offset_rad : *truth_offset_rad);
        out << std::setprecision(1) << "  simulated truth: camera turned "
            << sim.camera_rotation_deg << " deg" << (sim.camera_mirror ? ", mirrored" : "")
            << "; robot offset " << alpha_deg
            << " deg; rotation + offset = " << deg(degToRad(sim.camera_rotation_deg + alpha_deg))
            << " deg\n";
    }
}

// The --config file's settings (or the defaults) with the frame found.
int writeSettings(const std::string& path, pipeline::PipelineSettings settings,
                  const coils::CameraFrameFit& fit, std::ostream& out, std::ostream& err) {
    settings.coils.camera_rotation_deg = fit.frame.rotation_deg();
    settings.coils.camera_mirror = fit.frame.mirrored();
    std::ofstream file(path);
    file << pipeline::toJson(settings);
    file.close();
    if (!file) {
        err << "calibrate-frame: " << path << ": cannot write the settings file\n";
        return 1;
    }
    out << "  wrote " << path << " (coils.camera_rotation_deg, coils.camera_mirror)\n";
    return 0;
}

Plan planFrom(const ArgParser& p, const pipeline::PipelineSettings& settings) {
    Plan plan;
    if (p.given("select")) {
        const auto [x, y] = parsePair(p.get("select"), "--select");
        plan.select_px = PixelVec{x, y};
    }
    plan.calibration.field_magnitude_mT = settings.control.field_magnitude_mT;
    if (p.given("field-mT"))
        plan.calibration.field_magnitude_mT = p.getDouble("field-mT");
    plan.calibration.headings = static_cast<int>(p.getInt("headings"));
    plan.calibration.settle_s = p.getDouble("settle");
    plan.calibration.measure_s = p.getDouble("measure");
    try {
        const pipeline::FrameCalibration check(plan.calibration);
    } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
    }
    if (p.given("out"))
        plan.out = p.get("out");
    return plan;
}

}  // namespace

int calibrateFrameCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("calibrate-frame",
                "Finds the camera-to-coil frame: with the robot nearest --select (default: the\n"
                "centre of the image), points the field in --headings directions in turn, fits\n"
                "the rotation and whether the image is mirrored from the robot's motion, and\n"
                "writes them (coils.camera_rotation_deg, coils.camera_mirror) with --out into\n"
                "the settings (those of --config, or the defaults). Arms the coils. On the\n"
                "simulated microscope by default (frame by frame, as fast as the CPU allows).");
    addDeviceOptions(p);
    p.option("select", "X,Y", "the robot nearest to this pixel")
        .option("headings", "N", "field headings, spread round the circle (3..36)", "8")
        .option("settle", "S", "seconds for the robot to turn onto each heading", "1.5")
        .option("measure", "S", "seconds its motion is measured in each heading", "2.5")
        .option("field-mT", "B", "field magnitude (default: control.field_magnitude_mT)")
        .option("out", "FILE.json", "write the settings with the frame found here")
        .flag("realtime", "pace the simulated microscope at its frame rate on separate threads");
    if (!p.parse(args, out))
        return 0;
    pipeline::PipelineSettings settings = settingsFromOptions(p);
    const Plan plan = planFrom(p, settings);
    const bool realtime = p.given("realtime");
    settings.simulation.realtime = realtime;

    SignalWatch signals;
    Result<pipeline::Devices> devices = pipeline::openDevices(settings);
    if (!devices) {
        err << "calibrate-frame: " << devices.error().message << "\n";
        return 1;
    }
    out << "source: " << devices.value().camera->describe() << "\n"
        << "coils: " << devices.value().coils->describe() << "\n";
    const pipeline::StartupTracking startup = pipeline::startupTracking(settings, devices.value());
    settings.tracking = startup.tracking;
    const bool lockstep = settings.source.spec == "sim" && !realtime;
    const SteadyTime start = SteadyClock::now();
    const Outcome outcome =
        lockstep ? calibrateLockstep(std::move(devices.value()), settings, plan, signals, err)
                 : calibrateThreaded(std::move(devices.value()), settings, plan, signals, err);
    if (outcome.fault) {
        printFault(err, *outcome.fault, start);
        return kExitFault;
    }
    const auto& status = outcome.calibration;
    if (!status || status->running) {
        err << "calibrate-frame: " << (outcome.ended.empty() ? "did not finish" : outcome.ended)
            << "\n";
        return 1;
    }
    out << "calibrate-frame: " << status->samples.size() << " headings\n";
    printFit(out, *status, settings, outcome.truth_offset_rad);
    if (!status->fit) {
        err << "calibrate-frame: " << status->failure << "\n";
        return 1;
    }
    if (!status->fit->confident) {
        err << "calibrate-frame: not written: " << status->fit->verdict << "\n";
        return 1;
    }
    return plan.out.empty() ? 0 : writeSettings(plan.out, settings, *status->fit, out, err);
}

}  // namespace microsteer::cli
