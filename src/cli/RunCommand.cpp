// microsteer-cli run: the whole loop without a window, scriptable from start to end.

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <thread>

#include "ArgParser.h"
#include "Commands.h"
#include "SessionOptions.h"
#include "SignalWatch.h"
#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LockstepRunner.h"

namespace microsteer::cli {

namespace {

struct RunPlan {
    std::optional<long long> frames;
    std::optional<double> duration_s;
    std::optional<PixelVec> select_px;
    std::optional<ImageMicrons> target;
    std::vector<ImageMicrons> path;
    bool arm{false};
    bool realtime{false};
    std::string write_frames;
};

// Writes every processed frame, unannotated, as Motion-JPEG.
class RawFrameWriter {
  public:
    explicit RawFrameWriter(std::string path) : path_(std::move(path)) {}

    Result<void> write(const Frame& frame, double fps) {
        if (!writer_.isOpened()) {
            const bool color = frame.image.channels() > 1;
            if (!writer_.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                              fps, frame.image.size(), color)) {
                return makeError(ErrorCategory::Fatal,
                                 "--write-frames '" + path_ + "': cannot create the video file");
            }
        }
        if (frame.image.depth() == CV_8U && frame.image.channels() != 4) {
            writer_.write(frame.image);
        } else {
            frame.image.convertTo(scratch_, CV_8U,
                                  frame.image.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
            if (scratch_.channels() == 4)
                cv::cvtColor(scratch_, scratch_, cv::COLOR_BGRA2BGR);
            writer_.write(scratch_);
        }
        return {};
    }

  private:
    std::string path_;
    cv::VideoWriter writer_;
    cv::Mat scratch_;
};

struct Totals {
    std::uint64_t frames{0};
    std::uint64_t dropped{0};
    double wall_s{0.0};
    double latency_median_ms{0.0};
    double latency_p99_ms{0.0};
};

void printSummary(std::ostream& out, const Totals& totals, const TelemetrySample& last,
                  const std::string& end_reason) {
    out << std::fixed << std::setprecision(2);
    out << "frames: " << totals.frames << "\n";
    out << "achieved fps: " << (totals.wall_s > 0 ? totals.frames / totals.wall_s : 0.0) << "\n";
    out << "dropped frames: " << totals.dropped << "\n";
    out << "loop latency ms: median " << std::setprecision(3) << totals.latency_median_ms
        << ", p99 " << totals.latency_p99_ms << "\n";
    out << std::setprecision(2);
    out << "robot: " << toString(last.track_state);
    if (last.track_state != RobotTrackState::NoSelection) {
        out << " at (" << last.robot_px.x << ", " << last.robot_px.y << ") px";
        if (last.has_target)
            out << ", " << last.distance_to_goal_um << " um from the goal";
    }
    out << "\n";
    out << "field: " << (last.field_on ? "on" : "off");
    if (!last.field_on)
        out << " (" << toString(last.field_off_reason) << ")";
    out << "\n";
    if (!end_reason.empty())
        out << "ended: " << end_reason << "\n";
}

void postPlan(const RunPlan& plan, const ImageToLab& image_to_lab, auto& loop) {
    if (plan.select_px)
        loop.post(pipeline::SelectRobotAt{*plan.select_px});
    if (plan.target)
        loop.post(pipeline::SetTarget{image_to_lab.toLab(*plan.target)});
    if (!plan.path.empty()) {
        std::vector<LabVec_um> path_um;
        for (const ImageMicrons& p : plan.path)
            path_um.push_back(image_to_lab.toLab(p));
        loop.post(pipeline::SetPath{std::move(path_um)});
    }
    if (plan.arm)
        loop.post(pipeline::Arm{});
}

bool done(const RunPlan& plan, std::uint64_t frames, double elapsed_s) {
    if (plan.frames && static_cast<long long>(frames) >= *plan.frames)
        return true;
    if (plan.duration_s && elapsed_s >= *plan.duration_s)
        return true;
    return false;
}

// As fast as the CPU allows, one thread, deterministic: the simulated microscope by default.
int runLockstep(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                const RunPlan& plan, std::ostream& out, std::ostream& err) {
    SignalWatch signals;
    const ImageToLab image_to_lab = devices.image_to_lab;
    pipeline::LockstepRunner runner(std::move(devices), settings);
    postPlan(plan, image_to_lab, runner);
    std::optional<RawFrameWriter> writer;
    if (!plan.write_frames.empty())
        writer.emplace(plan.write_frames);
    const double fps = runner.devices().camera->nominalFps().value_or(30.0);

    const SteadyTime start = SteadyClock::now();
    std::optional<double> first_t;
    std::string end_reason;
    int status = 0;
    while (true) {
        if (const int s = signals.pending()) {
            end_reason = s == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)";
            break;
        }
        Result<void> stepped = runner.step();
        if (!stepped) {
            if (stepped.error().category == ErrorCategory::EndOfStream) {
                end_reason = "end of the source";
            } else {
                err << "microsteer-cli run: " << stepped.error().message << "\n";
                end_reason =
                    std::string("source failed (") + toString(stepped.error().category) + ")";
                status = 1;
            }
            break;
        }
        const Frame& frame = *runner.lastFrame();
        if (!first_t)
            first_t = frame.source_time_s;
        if (writer) {
            if (Result<void> w = writer->write(frame, fps); !w) {
                err << "microsteer-cli run: " << w.error().message << "\n";
                status = 1;
                break;
            }
        }
        if (done(plan, runner.framesProcessed(), frame.source_time_s - *first_t))
            break;
    }
    runner.devices().coils->safeStop();
    Totals totals;
    totals.frames = runner.framesProcessed();
    totals.dropped = runner.devices().camera->droppedFrames();
    totals.wall_s = toSeconds(SteadyClock::now() - start);
    totals.latency_median_ms = runner.core().latencies().quantile(0.5);
    totals.latency_p99_ms = runner.core().latencies().quantile(0.99);
    printSummary(out, totals, runner.telemetry(), end_reason);
    return status;
}

// The threaded loop, paced by the source (a camera, or the simulator in real time).
int runThreaded(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                const RunPlan& plan, std::ostream& out, std::ostream& err) {
    SignalWatch signals;  // before the threads start, so they inherit the blocked mask
    const ImageToLab image_to_lab = devices.image_to_lab;
    const double fps = devices.camera->nominalFps().value_or(30.0);
    pipeline::ClosedLoop loop(std::move(devices), settings);
    std::optional<RawFrameWriter> writer;
    if (!plan.write_frames.empty())
        writer.emplace(plan.write_frames);
    // Frames reach the writer from the loop thread; the writer is only touched there.
    std::string write_error;
    loop.setFrameObserver([&](const std::shared_ptr<const pipeline::LoopSnapshot>& s) {
        if (writer && s->frame && write_error.empty()) {
            if (Result<void> w = writer->write(*s->frame, fps); !w)
                write_error = w.error().message;
        }
    });
    postPlan(plan, image_to_lab, loop);
    const SteadyTime start = SteadyClock::now();
    loop.start();
    std::string end_reason;
    std::shared_ptr<const pipeline::LoopSnapshot> last;
    while (true) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (const int s = signals.pending()) {
            end_reason = s == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)";
            break;
        }
        last = loop.latestSnapshot();
        if (!last)
            continue;
        if (!last->message.empty() && last->message.rfind("source ", 0) == 0) {
            end_reason = last->message;
            break;
        }
        const double elapsed = toSeconds(SteadyClock::now() - start);
        if (done(plan, last->statistics.frames_processed, elapsed))
            break;
    }
    loop.stop();
    last = loop.latestSnapshot();
    if (!write_error.empty())
        err << "microsteer-cli run: " << write_error << "\n";
    Totals totals;
    totals.wall_s = toSeconds(SteadyClock::now() - start);
    if (last) {
        totals.frames = last->statistics.frames_processed;
        totals.dropped = last->statistics.frames_dropped;
        totals.latency_median_ms = last->statistics.latency_ms_median;
        totals.latency_p99_ms = last->statistics.latency_ms_p99;
    }
    printSummary(out, totals, last ? last->telemetry : TelemetrySample{}, end_reason);
    const bool failed = end_reason.find("end of stream") == std::string::npos &&
                        end_reason.rfind("source ", 0) == 0;
    return (failed || !write_error.empty()) ? 1 : 0;
}

}  // namespace

int runCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("run",
                "Runs the closed loop headless: capture -> track -> control -> coils, and prints\n"
                "statistics on exit. With the simulated microscope it runs as fast as the CPU\n"
                "allows and deterministically from --seed (unless --realtime).\n"
                "Coordinates: --select in pixels; --target and --path in micrometres in image\n"
                "axes (origin top-left, x right, y down, i.e. pixels x um/px).");
    addDeviceOptions(p);
    p.option("frames", "N", "stop after N frames")
        .option("duration", "S", "stop after S seconds (simulated time when not --realtime)")
        .option("select", "X,Y", "select the robot nearest to this pixel, however far")
        .option("target", "X,Y", "steer the selected robot to this point (um, image axes)")
        .option("path", "FILE.csv", "follow this path: one x_um,y_um per line (image axes)")
        .option("controller", "MODE", "paper | adaptive")
        .flag("arm", "arm the coils (without it the field stays off)")
        .flag("realtime", "pace a simulated microscope at its frame rate on separate threads")
        .option("write-frames", "FILE.avi", "write every frame, unannotated, as Motion-JPEG AVI");
    if (!p.parse(args, out))
        return 0;

    pipeline::PipelineSettings settings = settingsFromOptions(p);
    RunPlan plan;
    if (p.given("frames")) {
        plan.frames = p.getInt("frames");
        if (*plan.frames <= 0)
            throw UsageError("run: --frames must be a positive whole number");
    }
    if (p.given("duration")) {
        plan.duration_s = p.getDouble("duration");
        if (*plan.duration_s <= 0)
            throw UsageError("run: --duration must be positive seconds");
    }
    if (!plan.frames && !plan.duration_s)
        plan.frames = 300;
    if (p.given("select")) {
        const auto [x, y] = parsePair(p.get("select"), "--select");
        plan.select_px = PixelVec{x, y};
    }
    if (p.given("target") && p.given("path"))
        throw UsageError("run: give --target or --path, not both");
    if (p.given("target")) {
        const auto [x, y] = parsePair(p.get("target"), "--target");
        plan.target = ImageMicrons{x, y};
    }
    if (p.given("path"))
        plan.path = readPathFile(p.get("path"));
    if (p.given("controller")) {
        const std::string mode = p.get("controller");
        if (mode == "paper")
            settings.control = control::ControllerSettings::forMode(control::ControllerMode::Paper);
        else if (mode == "adaptive")
            settings.control.mode = control::ControllerMode::Adaptive;
        else
            throw UsageError("run: --controller must be paper or adaptive, got '" + mode + "'");
    }
    plan.arm = p.given("arm");
    plan.realtime = p.given("realtime");
    if (p.given("write-frames"))
        plan.write_frames = p.get("write-frames");
    const bool simulated_source = settings.source.spec == "sim";
    settings.simulation.realtime = plan.realtime;

    Result<pipeline::Devices> devices = pipeline::openDevices(settings);
    if (!devices) {
        err << "microsteer-cli run: " << devices.error().message << "\n";
        return 1;
    }
    err << "source: " << devices.value().camera->describe() << "\n"
        << "coils: " << devices.value().coils->describe() << "\n";
    if (simulated_source && !plan.realtime)
        return runLockstep(std::move(devices.value()), settings, plan, out, err);
    return runThreaded(std::move(devices.value()), settings, plan, out, err);
}

}  // namespace microsteer::cli
