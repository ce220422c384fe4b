// microsteer-cli run: the whole loop without a window, scriptable from start to end.

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "ArgParser.h"
#include "Commands.h"
#include "EventPrinter.h"
#include "FaultReport.h"
#include "FieldModeOptions.h"
#include "PostCommand.h"
#include "SessionOptions.h"
#include "SignalWatch.h"
#include "microsteer/control/GoalCheck.h"
#include "microsteer/pipeline/AnnotatedSnapshot.h"
#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/LockstepRunner.h"
#include "microsteer/pipeline/PathFile.h"
#include "microsteer/pipeline/SnapshotRecorder.h"
#include "microsteer/pipeline/StartupTracking.h"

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
    std::optional<record::RecordingSettings> recording;
    std::string snapshot_png;
    // --mode and its parameters (closed loop when not given), and the script to play.
    pipeline::FieldModeSettings field{};
    std::shared_ptr<const pipeline::FieldScript> script;
};

// The last processed frame with its overlays, at the camera's resolution, as PNG.
Result<void> saveAnnotatedSnapshot(const pipeline::LoopSnapshot& snapshot,
                                   const std::string& path) {
    if (Result<void> saved = pipeline::saveAnnotatedSnapshotPng(snapshot, path); !saved)
        return makeError(saved.error().category, "--snapshot: " + saved.error().message);
    return {};
}

// Starts the recorder the plan asks for (or none). Errors name the folder.
Result<std::unique_ptr<pipeline::SnapshotRecorder>> startRecorder(
    const RunPlan& plan, const pipeline::PipelineSettings& settings, const std::string& source,
    std::shared_ptr<const DeviceEventLog> events) {
    if (!plan.recording)
        return std::unique_ptr<pipeline::SnapshotRecorder>{};
    record::RecordingSettings r = *plan.recording;
    r.source_description = source;
    // Every event of the run, the devices' opening included.
    return pipeline::SnapshotRecorder::start(r, settings, std::move(events), 0);
}

// The recorder's own count of what the files hold (the sidecar says the same).
void printRecording(std::ostream& out, const pipeline::SnapshotRecorder& recorder,
                    const Result<void>& stopped) {
    const record::RecorderStatus s = recorder.status();
    out << "recorded: " << s.frames_written << " frames, " << s.frames_dropped << " dropped, "
        << s.telemetry_rows << " telemetry rows, " << s.events_written << " events, " << s.video_s
        << " s of video, " << s.bytes_on_disk / 1024 << " KiB in";
    for (const auto& f : s.files)
        out << " " << f.string();
    out << "\n";
    if (s.waits > 0) {
        out << "recording: the loop waited " << s.waits << " times (" << s.wait_s_total
            << " s in all) for the video encoders, so that no frame is lost\n";
    }
    if (!stopped)
        out << "recording error: " << stopped.error().message << "\n";
}

// Writes every processed frame, unannotated, as Motion-JPEG.
class RawFrameWriter {
  public:
    explicit RawFrameWriter(std::string path) : path_(std::move(path)) {}

    Result<void> write(const camera::Frame& frame, double fps) {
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
    pipeline::SessionTimingFigures session{};
    std::string scheduling;  // the threaded loop's; empty in lockstep
};

void printSummary(std::ostream& out, const Totals& totals, const TelemetrySample& last,
                  const std::string& end_reason) {
    out << std::fixed << std::setprecision(2);
    out << "frames: " << totals.frames << "\n";
    out << "achieved fps: " << (totals.wall_s > 0 ? totals.frames / totals.wall_s : 0.0) << "\n";
    out << "dropped frames: " << totals.dropped << "\n";
    out << "loop latency ms: median " << std::setprecision(3) << totals.latency_median_ms
        << ", p99 " << totals.latency_p99_ms << " (last " << pipeline::LatencyWindow::kCapacity
        << " frames); whole run: p99.9 " << totals.session.latency_ms_p999 << ", max "
        << totals.session.latency_ms_max << "\n";
    // Only the threaded loop waits for its frames: in lockstep a gap is the CPU's speed.
    if (!totals.scheduling.empty()) {
        out << "largest gap between processed frames: " << totals.session.largest_gap_ms << " ms ("
            << std::setprecision(2) << totals.session.largest_gap_intervals
            << " frame intervals, ending with the frame of " << std::setprecision(3)
            << totals.session.largest_gap_frame_time_s << " s, steady clock "
            << toSeconds(totals.session.largest_gap_ended_at.time_since_epoch()) << " s)\n";
        out << "gaps over " << std::setprecision(1) << pipeline::SessionTiming::kLateGapIntervals
            << " frame intervals: " << totals.session.late_gaps << "\n";
        out << "scheduling: " << totals.scheduling << "\n";
    }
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

Result<void> postPlan(const RunPlan& plan, const ImageToLab& image_to_lab, auto& loop) {
    std::vector<pipeline::LoopCommand> commands;
    commands.emplace_back(pipeline::SetFieldMode{plan.field, plan.script});
    if (plan.select_px)
        commands.emplace_back(pipeline::SelectRobotAt{*plan.select_px});
    if (plan.target)
        commands.emplace_back(pipeline::SetTarget{image_to_lab.toLab(*plan.target)});
    if (!plan.path.empty()) {
        std::vector<LabVec_um> path_um;
        for (const ImageMicrons& p : plan.path)
            path_um.push_back(image_to_lab.toLab(p));
        commands.emplace_back(pipeline::SetPath{std::move(path_um)});
    }
    if (plan.arm)
        commands.emplace_back(pipeline::Arm{});
    for (pipeline::LoopCommand& c : commands) {
        if (Result<void> posted = postCommand(loop, std::move(c)); !posted)
            return posted;
    }
    return {};
}

// The controller's own rule (control/GoalCheck.h), applied before the run so that a target
// or path point outside the view is a usage error naming it, as a bad flag is.
void checkGoalInView(const RunPlan& plan, const pipeline::Devices& devices,
                     const pipeline::PipelineSettings& settings) {
    if (!plan.target && plan.path.empty())
        return;
    const cv::Size size =
        devices.first_frame ? devices.first_frame->image.size()
                            : cv::Size(settings.simulation.width_px, settings.simulation.height_px);
    const auto view =
        control::FieldOfView_um::ofImage(size.width, size.height, devices.image_to_lab.umPerPx());
    control::Goal goal;
    if (plan.target)
        goal.target_um = devices.image_to_lab.toLab(*plan.target);
    for (const ImageMicrons& p : plan.path)
        goal.path_um.push_back(devices.image_to_lab.toLab(p));
    if (Result<void> valid = control::checkGoal(goal, view, settings.control); !valid)
        throw UsageError(std::string(plan.target ? "--target" : "--path") + ": " +
                         valid.error().message);
}

bool done(const RunPlan& plan, std::uint64_t frames, double elapsed_s) {
    if (plan.frames && static_cast<long long>(frames) >= *plan.frames)
        return true;
    if (plan.duration_s && elapsed_s >= *plan.duration_s)
        return true;
    return false;
}

// Lockstep, in source time: --duration S covers the frames exposed in [0, S), e.g. 300 at
// 30 fps for 10 s. Done when the next frame would start at S or later (half a frame
// interval of tolerance for rounding).
bool doneInSourceTime(const RunPlan& plan, std::uint64_t frames, double since_first_s,
                      double frame_interval_s) {
    return done(plan, frames, since_first_s + 1.5 * frame_interval_s);
}

struct RunEnd {
    std::string reason;
    int status{0};
};

// Hands a processed frame to --write-frames and the recorder.
Result<void> keepFrame(pipeline::LockstepRunner& runner, std::optional<RawFrameWriter>& writer,
                       pipeline::SnapshotRecorder* recorder, pipeline::LoopSnapshot& snapshot,
                       double fps) {
    if (writer) {
        if (Result<void> w = writer->write(*runner.lastFrame(), fps); !w)
            return w;
    }
    if (recorder) {
        runner.fillSnapshot(snapshot);
        recorder->record(snapshot);
    }
    return {};
}

// Steps until the plan is done, the source ends, a fault is latched or a signal arrives.
RunEnd stepUntilDone(pipeline::LockstepRunner& runner, const RunPlan& plan, SignalWatch& signals,
                     std::optional<RawFrameWriter>& writer, pipeline::SnapshotRecorder* recorder,
                     pipeline::LoopSnapshot& snapshot, EventPrinter& events, std::ostream& err) {
    const double fps = runner.devices().camera->nominalFps().value_or(30.0);
    // A signal ends the wait for a frame too: a source that stopped delivering cannot hold
    // the run (or Ctrl-C) hostage.
    const pipeline::LockstepRunner::Interrupted interrupted = [&] {
        return signals.pending() != 0;
    };
    std::optional<double> first_t;
    while (true) {
        if (const int s = signals.pending())
            return {s == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)", 0};
        const Result<void> stepped = runner.step(std::chrono::milliseconds(2000), interrupted);
        events.printNew(err);
        if (!stepped && !runner.core().fault()) {
            if (signals.pending())
                continue;  // said at the top of the loop
            if (stepped.error().category == ErrorCategory::EndOfStream)
                return {"end of the source", 0};
            err << "microsteer-cli run: " << stepped.error().message << "\n";
            return {std::string("source failed (") + toString(stepped.error().category) + ")", 1};
        }
        if (stepped) {
            if (!first_t)
                first_t = runner.lastFrame()->source_time_s;
            if (Result<void> kept = keepFrame(runner, writer, recorder, snapshot, fps); !kept) {
                err << "microsteer-cli run: " << kept.error().message << "\n";
                return {"", 1};
            }
        }
        // Nobody can arm again in a scripted run: a latched fault ends it.
        if (const auto& fault = runner.core().fault())
            return {"fault (" + std::string(toString(fault->reason)) + ")", kExitFault};
        if (runner.telemetry().field_off_reason == FieldOffReason::ScriptEnded)
            return {"script ended", 0};
        if (doneInSourceTime(plan, runner.framesProcessed(),
                             runner.lastFrame()->source_time_s - *first_t, 1.0 / fps))
            return {"", 0};
    }
}

// As fast as the CPU allows, one thread, deterministic: the simulated microscope by default.
int runLockstep(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                const RunPlan& plan, SignalWatch& signals, EventPrinter& events, std::ostream& out,
                std::ostream& err) {
    const ImageToLab image_to_lab = devices.image_to_lab;
    pipeline::LockstepRunner runner(std::move(devices), settings);
    if (Result<void> posted = postPlan(plan, image_to_lab, runner); !posted) {
        err << "microsteer-cli run: " << posted.error().message << "\n";
        return 1;
    }
    std::optional<RawFrameWriter> writer;
    if (!plan.write_frames.empty())
        writer.emplace(plan.write_frames);
    auto recorder =
        startRecorder(plan, settings, runner.devices().camera->describe(), runner.events());
    if (!recorder) {
        err << "microsteer-cli run: " << recorder.error().message << "\n";
        return 1;
    }
    pipeline::LoopSnapshot snapshot;

    const SteadyTime start = SteadyClock::now();
    const RunEnd end =
        stepUntilDone(runner, plan, signals, writer, recorder.value().get(), snapshot, events, err);
    int status = end.status;
    runner.stopCoils();
    events.printNew(err);
    Totals totals;
    totals.frames = runner.framesProcessed();
    totals.dropped = runner.devices().camera->droppedFrames() + runner.framesUnreadable();
    totals.wall_s = toSeconds(SteadyClock::now() - start);
    totals.latency_median_ms = runner.core().latencies().quantile(0.5);
    totals.latency_p99_ms = runner.core().latencies().quantile(0.99);
    totals.session = runner.core().sessionTiming().figures();
    printSummary(out, totals, runner.telemetry(), end.reason);
    if (runner.framesUnreadable() > 0) {
        err << "microsteer-cli run: skipped " << runner.framesUnreadable()
            << " unreadable image(s); the last: " << runner.lastUnreadableMessage() << "\n";
    }
    if (runner.core().fault())
        printFault(err, *runner.core().fault(), start);
    if (!plan.snapshot_png.empty()) {
        runner.fillSnapshot(snapshot);
        if (Result<void> saved = saveAnnotatedSnapshot(snapshot, plan.snapshot_png); !saved) {
            err << "microsteer-cli run: " << saved.error().message << "\n";
            status = status == 0 ? 1 : status;
        } else {
            out << "snapshot: " << plan.snapshot_png << "\n";
        }
    }
    if (recorder.value()) {
        const Result<void> stopped = recorder.value()->stop();
        printRecording(out, *recorder.value(), stopped);
        if (!stopped && status == 0)
            status = 1;
    }
    return status;
}

// Watches the threaded loop until the plan is done, the source ends, a fault is latched or a
// signal arrives; why it ended ("" when the plan is done).
std::string watchUntilDone(const pipeline::ClosedLoop& loop, const RunPlan& plan,
                           SignalWatch& signals, SteadyTime start, EventPrinter& events,
                           std::ostream& err) {
    while (true) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        events.printNew(err);
        if (const int s = signals.pending())
            return s == SIGINT ? "interrupted (SIGINT)" : "terminated (SIGTERM)";
        const std::shared_ptr<const pipeline::LoopSnapshot> last = loop.latestSnapshot();
        if (!last)
            continue;
        // Nobody can arm again in a scripted run: a latched fault ends it.
        if (last->fault)
            return "fault (" + std::string(toString(last->fault->reason)) + ")";
        if (last->telemetry.field_off_reason == FieldOffReason::ScriptEnded)
            return "script ended";
        if (!last->message.empty() && last->message.rfind("source ", 0) == 0)
            return last->message;
        const double elapsed = toSeconds(SteadyClock::now() - start);
        if (done(plan, last->statistics.frames_processed, elapsed))
            return "";
    }
}

// The threaded loop, paced by the source (a camera, or the simulator in real time).
int runThreaded(pipeline::Devices devices, const pipeline::PipelineSettings& settings,
                const RunPlan& plan, SignalWatch& signals, EventPrinter& events, std::ostream& out,
                std::ostream& err) {
    const ImageToLab image_to_lab = devices.image_to_lab;
    const double fps = devices.camera->nominalFps().value_or(30.0);
    auto recorder = startRecorder(plan, settings, devices.camera->describe(), devices.events);
    if (!recorder) {
        err << "microsteer-cli run: " << recorder.error().message << "\n";
        return 1;
    }
    pipeline::ClosedLoop loop(std::move(devices), settings);
    std::optional<RawFrameWriter> writer;
    if (!plan.write_frames.empty())
        writer.emplace(plan.write_frames);
    // Snapshots reach the writer and the recorder on the loop thread; both are only touched
    // there until loop.stop() has joined it.
    std::string write_error;
    pipeline::SnapshotRecorder* snapshot_recorder = recorder.value().get();
    loop.setFrameObserver([&](const std::shared_ptr<const pipeline::LoopSnapshot>& s) {
        if (writer && s->frame && write_error.empty()) {
            if (Result<void> w = writer->write(*s->frame, fps); !w)
                write_error = w.error().message;
        }
        if (snapshot_recorder)
            snapshot_recorder->record(*s);
    });
    if (Result<void> posted = postPlan(plan, image_to_lab, loop); !posted) {
        err << "microsteer-cli run: " << posted.error().message << "\n";
        return 1;
    }
    const SteadyTime start = SteadyClock::now();
    loop.start();
    const std::string end_reason = watchUntilDone(loop, plan, signals, start, events, err);
    loop.stop();
    events.printNew(err);
    const std::shared_ptr<const pipeline::LoopSnapshot> last = loop.latestSnapshot();
    if (!write_error.empty())
        err << "microsteer-cli run: " << write_error << "\n";
    Totals totals;
    totals.wall_s = toSeconds(SteadyClock::now() - start);
    if (last) {
        totals.frames = last->statistics.frames_processed;
        totals.dropped = last->statistics.frames_dropped;
        totals.latency_median_ms = last->statistics.latency_ms_median;
        totals.latency_p99_ms = last->statistics.latency_ms_p99;
        totals.session = last->statistics.session;
        totals.scheduling = last->scheduling;
    }
    printSummary(out, totals, last ? last->telemetry : TelemetrySample{}, end_reason);
    if (last && last->fault)
        printFault(err, *last->fault, start);
    bool recording_failed = false;
    if (!plan.snapshot_png.empty() && last) {
        if (Result<void> saved = saveAnnotatedSnapshot(*last, plan.snapshot_png); !saved) {
            err << "microsteer-cli run: " << saved.error().message << "\n";
            recording_failed = true;
        } else {
            out << "snapshot: " << plan.snapshot_png << "\n";
        }
    }
    if (recorder.value()) {
        const Result<void> stopped = recorder.value()->stop();
        printRecording(out, *recorder.value(), stopped);
        recording_failed = !stopped;
    }
    if (last && last->fault)
        return kExitFault;
    const bool failed = end_reason.find("end of stream") == std::string::npos &&
                        end_reason.rfind("source ", 0) == 0;
    return (failed || recording_failed || !write_error.empty()) ? 1 : 0;
}

// Opens the devices; a failure names the device and what was tried (as the window does):
// "coils: tty:/dev/ttyACM0: connect failed: cannot open serial port …".
Result<pipeline::Devices> openDevicesOrSay(const pipeline::PipelineSettings& settings,
                                           const std::shared_ptr<DeviceEventLog>& event_log,
                                           EventPrinter& events, std::ostream& err) {
    pipeline::DeviceRole opening = pipeline::DeviceRole::Source;
    Result<pipeline::Devices> devices = pipeline::openDevices(
        settings, [&](pipeline::DeviceRole role) { opening = role; }, event_log);
    events.printNew(err);
    if (!devices) {
        err << "microsteer-cli run: " << pipeline::deviceLabel(opening, settings) << ": "
            << (opening == pipeline::DeviceRole::Coils ? "connect" : "open")
            << " failed: " << devices.error().message << "\n";
    }
    return devices;
}

void declareRunOptions(ArgParser& p) {
    addDeviceOptions(p);
    p.option("frames", "N", "stop after N frames")
        .option("duration", "S", "stop after S seconds (simulated time when not --realtime)")
        .option("select", "X,Y", "select the robot nearest to this pixel, however far")
        .option("target", "X,Y", "steer the selected robot to this point (um, image axes)")
        .option("path", "FILE.csv", "follow this path: one x_um,y_um per line (image axes)")
        .option("controller", "MODE", "paper | paper-as-coded | adaptive");
    addFieldModeOptions(p);
    p.flag("arm", "arm the coils (without it the field stays off)")
        .flag("realtime",
              "pace a simulated microscope or a recording at its frame rate on separate threads")
        .option("write-frames", "FILE.avi", "write every frame, unannotated, as Motion-JPEG AVI")
        .option("record", "FOLDER",
                "record the annotated video, telemetry CSV, tracks CSV and a JSON sidecar there")
        .flag("raw", "with --record: also the raw video")
        .option("format", "NAME",
                "video format for --record: mjpeg (MKV) | ffv1 (MKV, lossless) | h264 (MP4)",
                "mjpeg")
        .option("log", "FOLDER", "record telemetry CSV, tracks CSV and the sidecar (no video)")
        .option("snapshot", "FILE.png", "save the last frame with its overlays as PNG at the end")
        .flag("verbose",
              "print each device event (open, connect, arm, disarm, fault, limit hit, e-stop, "
              "stall, end of the source) on stderr as it happens");
}

// --frames and --duration (300 frames when neither is given).
void readStopOptions(const ArgParser& p, RunPlan& plan) {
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
}

// --select, --target and --path.
void readGoalOptions(const ArgParser& p, RunPlan& plan) {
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
    if (p.given("path")) {
        Result<std::vector<ImageMicrons>> path = pipeline::readPathFile(p.get("path"));
        if (!path)
            throw UsageError("--path " + path.error().message);
        plan.path = std::move(path.value());
    }
}

void readControllerOption(const ArgParser& p, pipeline::PipelineSettings& settings) {
    if (!p.given("controller"))
        return;
    const std::string mode = p.get("controller");
    const std::optional<control::ControllerMode> parsed = control::parseControllerMode(mode);
    if (!parsed)
        throw UsageError("run: --controller must be paper, paper-as-coded or adaptive, got '" +
                         mode + "'");
    if (*parsed == control::ControllerMode::Adaptive)
        settings.control.mode = control::ControllerMode::Adaptive;
    else
        settings.control = control::ControllerSettings::forMode(*parsed);
}

// --write-frames, --snapshot, --record, --raw, --format and --log.
void readOutputOptions(const ArgParser& p, const pipeline::PipelineSettings& settings,
                       RunPlan& plan) {
    if (p.given("write-frames"))
        plan.write_frames = p.get("write-frames");
    if (p.given("snapshot"))
        plan.snapshot_png = p.get("snapshot");
    if (p.given("record") && p.given("log"))
        throw UsageError("run: give --record or --log, not both (--record includes the log)");
    if (p.given("raw") && !p.given("record"))
        throw UsageError("run: --raw goes with --record");
    if (p.given("record") || p.given("log")) {
        record::RecordingSettings r;
        r.folder = p.given("record") ? p.get("record") : p.get("log");
        r.annotated_video = p.given("record");
        r.raw_video = p.given("raw");
        Result<record::VideoFormat> format = record::parseVideoFormat(p.get("format"));
        if (!format)
            throw UsageError("run: --format: " + format.error().message);
        r.format = format.value();
        r.container_fps = settings.source.spec == "sim" ? settings.simulation.fps
                          : settings.source.fps > 0     ? settings.source.fps
                                                        : 30.0;
        plan.recording = r;
    }
}

// What the run is to do, from the options, in the order they are checked (so that of two bad
// options the same one is named first). Adjusts the controller and field settings.
RunPlan readRunPlan(const ArgParser& p, pipeline::PipelineSettings& settings) {
    RunPlan plan;
    readStopOptions(p, plan);
    readGoalOptions(p, plan);
    readControllerOption(p, settings);
    plan.script = fieldModeFromOptions(p, settings);
    plan.field = settings.field;
    plan.arm = p.given("arm");
    plan.realtime = p.given("realtime");
    readOutputOptions(p, settings, plan);
    return plan;
}

}  // namespace

int runCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("run",
                "Runs the closed loop headless: capture -> track -> control -> coils, and prints\n"
                "statistics on exit. The simulated microscope, files, image sequences and replays\n"
                "run frame by frame as fast as the CPU allows (the simulator deterministically\n"
                "from --seed) unless --realtime; live cameras run on the threaded loop.\n"
                "Coordinates: --select in pixels; --target and --path in micrometres in image\n"
                "axes (origin top-left, x right, y down, i.e. pixels x um/px).");
    declareRunOptions(p);
    if (!p.parse(args, out))
        return 0;

    pipeline::PipelineSettings settings = settingsFromOptions(p);
    const RunPlan plan = readRunPlan(p, settings);
    // Recorded material (the simulator, files, image sequences, replays) is processed frame by
    // frame on one thread, so no frame is skipped; live cameras run on the threaded loop.
    const std::string& spec = settings.source.spec;
    const bool recorded_material = spec == "sim" || spec.rfind("file:", 0) == 0 ||
                                   spec.rfind("images:", 0) == 0 || spec.rfind("replay:", 0) == 0;
    settings.simulation.realtime = plan.realtime;
    if (plan.realtime)
        settings.source.play_at_frame_rate = true;

    // Before any device starts a thread (the amplifier driver has one), so every thread
    // inherits the blocked SIGINT/SIGTERM and only the run loop sees them.
    SignalWatch signals;
    // The session's event log: --verbose prints it, a recording stores it (events.csv).
    const auto event_log = std::make_shared<DeviceEventLog>();
    EventPrinter events(event_log, "microsteer-cli run: ", p.given("verbose"));
    Result<pipeline::Devices> devices = openDevicesOrSay(settings, event_log, events, err);
    if (!devices)
        return 1;
    out << "source: " << devices.value().camera->describe() << "\n"
        << "coils: " << devices.value().coils->describe() << "\n";
    // A source without detector settings chosen for it starts with settings estimated from its
    // first frame (pipeline/StartupTracking.h); say which.
    checkGoalInView(plan, devices.value(), settings);
    if (Result<void> f = pipeline::checkFrequencyForFrameRate(
            settings.field, devices.value().camera->nominalFps().value_or(0.0));
        !f)
        throw UsageError("run: --rolling-frequency-hz: " + f.error().message);
    const pipeline::StartupTracking startup = pipeline::startupTracking(settings, devices.value());
    settings.tracking = startup.tracking;
    if (!startup.report.empty())
        out << "tracking: " << startup.report << "\n";
    if (recorded_material && !plan.realtime)
        return runLockstep(std::move(devices.value()), settings, plan, signals, events, out, err);
    return runThreaded(std::move(devices.value()), settings, plan, signals, events, out, err);
}

}  // namespace microsteer::cli
