// microsteer-cli trials: whole closed loops in the simulated world, summarised in one table.

#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "ArgParser.h"
#include "Commands.h"
#include "EventPrinter.h"
#include "ProgressLine.h"
#include "microsteer/pipeline/TrialHarness.h"

namespace microsteer::cli {

namespace {

using pipeline::TrialConfig;
using pipeline::TrialResult;
using pipeline::TrialSummary;
using pipeline::TrialTask;

nlohmann::json orNull(const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string cell(const std::optional<double>& v, int precision) {
    if (!v)
        return "n/a";
    std::ostringstream s;
    s << std::fixed << std::setprecision(precision) << *v;
    return s.str();
}

void writeCsv(const std::string& path, const std::vector<TrialResult>& results) {
    std::ofstream csv(path);
    if (!csv)
        throw std::runtime_error("--csv '" + path + "': cannot create the file");
    csv << "trial,seed,success,failure,straight_line_s,arrival_s,time_ratio,hold_radius_um,"
           "path_rms_um,true_offset_deg,offset_estimate_deg,latency_ms_median,latency_ms_p99,"
           "frames\n";
    for (const TrialResult& r : results) {
        csv << r.index << ',' << r.seed << ',' << (r.success ? 1 : 0) << ",\"" << r.failure << "\","
            << r.straight_line_s << ',' << r.arrival_s << ',' << r.time_ratio << ','
            << r.hold_radius_um << ',' << r.path_rms_um << ',' << r.true_offset_deg << ','
            << r.final_offset_estimate_deg << ',' << r.latency_ms_median << ',' << r.latency_ms_p99
            << ',' << r.frames << '\n';
    }
    if (!csv)
        throw std::runtime_error("--csv '" + path + "': write failed (disk full?)");
}

// What calibrate-frame should find in a simulated trial: the camera's rotation plus the
// robot's offset in the world's axes (the frame's ground truth reverses it behind a mirror).
double expectedRotation_deg(const TrialConfig& config, const TrialResult& r) {
    const double offset_deg = config.camera_mirror ? -r.true_offset_deg : r.true_offset_deg;
    return std::remainder(config.camera_rotation_deg + offset_deg, 360.0);
}

// --magnetic, --no-axial-offset and --field-mT (docs/control.md, "Induced moments").
void readMagneticOptions(const ArgParser& p, TrialConfig& config) {
    const std::string magnetic = p.get("magnetic");
    if (magnetic == "dipole")
        config.magnetic_model = sim::MagneticModelKind::Dipole;
    else if (magnetic == "induced")
        config.magnetic_model = sim::MagneticModelKind::Induced;
    else
        throw UsageError("trials: --magnetic must be dipole or induced, got '" + magnetic + "'");
    config.axial_offset_when_induced = !p.given("no-axial-offset");
    if (p.given("field-mT")) {
        const double b = p.getDouble("field-mT");
        if (!(b > 0.0))
            throw UsageError("trials: --field-mT must be positive");
        config.field_mT = b;
    }
}

void declareTrialsOptions(ArgParser& p) {
    p.option("task", "target|path", "which task", "target")
        .option("controller", "paper|paper-as-coded|adaptive", "which controller", "adaptive")
        .option("mode", "closed-loop|rolling",
                "closed-loop: orient a swimmer's moment; rolling: roll a fuel-free bead with a "
                "rotating field whose heading the controller chooses (--speed-um-s unused)",
                "closed-loop")
        .option("rolling-frequency-hz", "F", "rolling: the field's frequency", "1.5")
        .option("rolling-amplitude-mt", "B", "rolling: the field's amplitude", "2")
        .option("magnetic", "dipole|induced", "the robot's magnetic model (docs/simulation.md)",
                "dipole")
        .option("field-mT", "B",
                "the controller's in-plane field magnitude (default: 1 for dipole, 2 for "
                "induced)")
        .option("trials", "N", "number of trials", "10")
        .option("seed", "S", "seed of the first trial (trial i uses S+i)", "1")
        .option("speed-um-s", "V", "robot self-propulsion speed", "8")
        .option("offset-drift-deg-min", "D", "steady drift of the hidden magnetic offset, deg/min",
                "0")
        .option("offset-walk-deg-min", "W", "random walk of the hidden offset, rms deg per minute",
                "0")
        .option("noise-scale", "K", "camera noise, times the default", "1")
        .option("fps", "F", "camera frame rate", "30")
        .option("latency-ms", "L", "extra actuation latency of the coils", "0")
        .option("distractors", "M", "other particles in view", "6")
        .option("world", "default|realistic", "the picture (docs/simulation.md)", "default")
        .option("distance-um", "R", "target task: distance to the target", "150")
        .option("camera-rotation-deg", "A",
                "the simulated camera turned by A deg against the coils (simulation.md)", "0")
        .flag("camera-mirror", "the simulated camera's image is mirrored against the coils")
        .flag("calibrate-frame",
              "run calibrate-frame first in each trial and steer with the frame it finds")
        .option("jobs", "J", "trials run in parallel", "1")
        .option("csv", "FILE", "write one row per trial")
        .flag("no-axial-offset",
              "under --magnetic induced, run the adaptive controller as for a dipole (the "
              "offset modulo 360 deg), for comparison")
        .option("velocity-noise", "independent-steps|covariance",
                "the adaptive velocity window's noise model (control.velocity_noise_model)",
                "independent-steps")
        .flag("json", "print the summary as one JSON object instead of the table")
        .flag("verbose",
              "one line per trial on stderr as it ends, after its device events (connect, arm, "
              "limit hits, stop; the progress line on a terminal is shown either way)");
}

double positiveOption(const ArgParser& p, const char* name) {
    const double v = p.getDouble(name);
    if (v <= 0.0)
        throw UsageError(std::string("trials: --") + name + " must be positive");
    return v;
}

double nonNegativeOption(const ArgParser& p, const char* name) {
    const double v = p.getDouble(name);
    if (v < 0.0)
        throw UsageError(std::string("trials: --") + name + " must be >= 0");
    return v;
}

// --task and --controller.
void readTaskOptions(const ArgParser& p, TrialConfig& config) {
    const std::string task = p.get("task");
    if (task == "target")
        config.task = TrialTask::Target;
    else if (task == "path")
        config.task = TrialTask::Path;
    else
        throw UsageError("trials: --task must be target or path, got '" + task + "'");
    const std::string mode = p.get("controller");
    const std::optional<control::ControllerMode> parsed = control::parseControllerMode(mode);
    if (!parsed)
        throw UsageError("trials: --controller must be paper, paper-as-coded or adaptive, got '" +
                         mode + "'");
    config.mode = *parsed;
    const std::string noise = p.get("velocity-noise");
    if (noise == "independent-steps")
        config.velocity_noise_model = control::VelocityNoiseModel::IndependentSteps;
    else if (noise == "covariance")
        config.velocity_noise_model = control::VelocityNoiseModel::Covariance;
    else
        throw UsageError("trials: --velocity-noise must be independent-steps or covariance, got '" +
                         noise + "'");
}

// --mode, --trials and --seed.
void readRunOptions(const ArgParser& p, TrialConfig& config) {
    const std::string field_mode = p.get("mode");
    if (field_mode != "closed-loop" && field_mode != "rolling")
        throw UsageError("trials: --mode must be closed-loop or rolling, got '" + field_mode + "'");
    config.rolling = field_mode == "rolling";
    const long long trials = p.getInt("trials");
    if (trials <= 0 || trials > 100000)
        throw UsageError("trials: --trials must be in 1..100000");
    config.trials = static_cast<int>(trials);
    const long long seed = p.getInt("seed");
    if (seed < 0)
        throw UsageError("trials: --seed must be non-negative");
    config.seed = static_cast<std::uint64_t>(seed);
}

// The simulated robot, camera and coils: --speed-um-s .. --calibrate-frame.
void readWorldOptions(const ArgParser& p, TrialConfig& config) {
    config.speed_um_s = positiveOption(p, "speed-um-s");
    config.offset_drift_deg_per_min = p.getDouble("offset-drift-deg-min");
    config.offset_walk_deg_per_min = nonNegativeOption(p, "offset-walk-deg-min");
    config.noise_scale = nonNegativeOption(p, "noise-scale");
    config.fps = positiveOption(p, "fps");
    config.latency_ms = nonNegativeOption(p, "latency-ms");
    const long long distractors = p.getInt("distractors");
    if (distractors < 0 || distractors > 200)
        throw UsageError("trials: --distractors must be in 0..200");
    config.distractors = static_cast<int>(distractors);
    config.distance_um = positiveOption(p, "distance-um");
    config.camera_rotation_deg = p.getDouble("camera-rotation-deg");
    if (!(std::abs(config.camera_rotation_deg) <= 360.0))
        throw UsageError("trials: --camera-rotation-deg must be in -360..360");
    config.camera_mirror = p.given("camera-mirror");
    config.calibrate_frame = p.given("calibrate-frame");
}

// --rolling-frequency-hz and --rolling-amplitude-mt; read after --fps, which bounds the first.
void readRollingOptions(const ArgParser& p, TrialConfig& config) {
    config.rolling_frequency_Hz = positiveOption(p, "rolling-frequency-hz");
    config.rolling_amplitude_mT = positiveOption(p, "rolling-amplitude-mt");
    if (config.rolling && 2.0 * config.rolling_frequency_Hz >= config.fps)
        throw UsageError(
            "trials: --rolling-frequency-hz must be below half of --fps (the loop "
            "renders the field once per frame)");
    if (config.rolling_amplitude_mT > 50.0)
        throw UsageError("trials: --rolling-amplitude-mt must be at most 50");
}

// Everything the trials command was asked for, checked, in the order the options are read
// (so that of two bad options the same one is named first).
struct TrialsRequest {
    TrialConfig config;
    // As given, for the summary's header.
    std::string task;
    std::string controller;
    std::string magnetic;
    long long jobs = 1;
    bool verbose = false;
};

TrialsRequest readTrialsRequest(const ArgParser& p) {
    TrialsRequest request;
    TrialConfig& config = request.config;
    readTaskOptions(p, config);
    readMagneticOptions(p, config);
    readRunOptions(p, config);
    readWorldOptions(p, config);
    readRollingOptions(p, config);
    const std::optional<sim::WorldPreset> world = sim::parseWorldPreset(p.get("world"));
    if (!world)
        throw UsageError("trials: --world must be default or realistic, got '" + p.get("world") +
                         "'");
    config.world = *world;
    request.jobs = p.getInt("jobs");
    if (request.jobs < 1 || request.jobs > 64)
        throw UsageError("trials: --jobs must be in 1..64");
    request.task = p.get("task");
    request.controller = p.get("controller");
    request.magnetic = p.get("magnetic");
    request.verbose = p.given("verbose");
    return request;
}

// What the trials produced: one result a trial, every frame's loop latency, and the first
// error that stopped them (empty when none did).
struct TrialRuns {
    std::vector<TrialResult> results;
    std::vector<double> latencies_ms;
    std::string failure;
};

// --verbose: the trial's device events, then one line on how it ended.
void printTrialEnd(int index, const TrialResult& r, const std::shared_ptr<DeviceEventLog>& events,
                   SteadyTime trial_start, ProgressLine& progress) {
    EventPrinter printer(events, "trial " + std::to_string(index) + ": ", true, trial_start);
    printer.printNew([&](const std::string& line) { progress.print(line); });
    std::ostringstream line;
    line << "trial " << r.index << " (seed " << r.seed
         << "): " << (r.success ? "success" : "failed: " + r.failure) << ", " << std::fixed
         << std::setprecision(1) << r.arrival_s << " s, " << r.frames << " frames";
    progress.print(line.str());
}

// Runs the trials on `jobs` threads, each taking the next trial index until none is left
// or one trial throws.
TrialRuns runTrials(const TrialsRequest& request, std::ostream& err) {
    const TrialConfig& config = request.config;
    TrialRuns runs;
    runs.results.resize(static_cast<std::size_t>(config.trials));
    std::mutex latencies_mutex;
    std::atomic<int> next{0};
    std::mutex failure_mutex;
    // On stderr, so that the table or the JSON on stdout stays clean.
    ProgressLine progress(err, "trials", static_cast<std::uint64_t>(config.trials),
                          ProgressLine::isTerminal(STDERR_FILENO));
    auto worker = [&] {
        std::vector<double> mine;
        for (int i = next++; i < config.trials; i = next++) {
            try {
                const auto events = request.verbose ? std::make_shared<DeviceEventLog>() : nullptr;
                const SteadyTime trial_start = SteadyClock::now();
                const TrialResult& r = runs.results[static_cast<std::size_t>(i)] =
                    pipeline::runTrial(config, i, mine, events);
                if (request.verbose)
                    printTrialEnd(i, r, events, trial_start, progress);
                progress.advance();
            } catch (const std::exception& e) {
                std::lock_guard lock(failure_mutex);
                runs.failure = e.what();
                next = config.trials;
            }
        }
        std::lock_guard lock(latencies_mutex);
        runs.latencies_ms.insert(runs.latencies_ms.end(), mine.begin(), mine.end());
    };
    std::vector<std::thread> pool;
    for (long long j = 0; j < request.jobs; ++j)
        pool.emplace_back(worker);
    for (std::thread& t : pool)
        t.join();
    progress.finish();
    return runs;
}

void printJsonSummary(std::ostream& out, const TrialsRequest& request, const TrialSummary& s) {
    const TrialConfig& config = request.config;
    nlohmann::json j;
    j["task"] = request.task;
    j["controller"] = request.controller;
    j["magnetic"] = request.magnetic;
    j["field_mT"] = pipeline::trialFieldMagnitude_mT(config);
    j["world"] = std::string(sim::worldPresetName(config.world));
    j["trials"] = s.trials;
    j["success_rate"] = s.success_rate;
    j["time_ratio_median"] = orNull(s.time_ratio_median);
    j["time_ratio_p90"] = orNull(s.time_ratio_p90);
    j["hold_radius_um_median"] = orNull(s.hold_radius_um_median);
    j["path_rms_um"] = orNull(s.path_rms_um);
    j["path_completion_s_median"] = orNull(s.path_completion_s_median);
    j["latency_ms_median"] = s.latency_ms_median;
    j["latency_ms_p99"] = s.latency_ms_p99;
    j["stopped_by_handedness_check"] = s.stopped_by_handedness_check;
    out << j.dump() << "\n";
}

void printSummaryTable(std::ostream& out, const TrialsRequest& request, const TrialSummary& s) {
    const TrialConfig& config = request.config;
    out << "task " << request.task << ", controller " << request.controller << ", magnetic "
        << request.magnetic << " at " << pipeline::trialFieldMagnitude_mT(config) << " mT, "
        << s.trials << " trials, seed " << config.seed << "\n";
    out << std::left << std::setw(34) << "success rate" << cell(s.success_rate * 100.0, 1) << " %\n"
        << std::setw(34) << "time / straight-line, median" << cell(s.time_ratio_median, 3) << "\n"
        << std::setw(34) << "time / straight-line, p90" << cell(s.time_ratio_p90, 3) << "\n"
        << std::setw(34) << "holding radius um, median" << cell(s.hold_radius_um_median, 2) << "\n"
        << std::setw(34) << "path RMS cross-track um" << cell(s.path_rms_um, 2) << "\n"
        << std::setw(34) << "path completion s, median" << cell(s.path_completion_s_median, 1)
        << "\n"
        << std::setw(34) << "loop latency ms, median" << cell(s.latency_ms_median, 3) << "\n"
        << std::setw(34) << "loop latency ms, p99" << cell(s.latency_ms_p99, 3) << "\n"
        << std::setw(34) << "stopped by the handedness check" << s.stopped_by_handedness_check
        << "\n";
}

// Under the table: what calibrate-frame found in each trial, and why each failed trial failed.
void printTrialNotes(std::ostream& out, const TrialConfig& config,
                     const std::vector<TrialResult>& results) {
    for (const TrialResult& r : results) {
        if (config.calibrate_frame && r.failure.rfind("calibrate-frame", 0) != 0)
            out << "  trial " << r.index << ": calibrate-frame found " << std::fixed
                << std::setprecision(1) << r.calibrated_rotation_deg << " deg"
                << (r.calibrated_mirror ? ", mirrored" : "") << ", residual "
                << r.calibration_residual_deg << " deg (truth: rotation + robot offset "
                << expectedRotation_deg(config, r) << " deg)\n";
        if (!r.success)
            out << "  trial " << r.index << " (seed " << r.seed << "): " << r.failure << "\n";
    }
}

}  // namespace

int trialsCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("trials",
                "Runs whole closed loops in the simulated world as fast as the CPU allows,\n"
                "through the real tracker (never ground truth), and prints one summary table.\n"
                "Task 'target': reach a point --distance-um away, then hold for 10 s.\n"
                "Task 'path': follow a drawn-like S curve spanning 150 um. See docs/control.md.");
    declareTrialsOptions(p);
    if (!p.parse(args, out))
        return 0;
    const TrialsRequest request = readTrialsRequest(p);

    const TrialRuns runs = runTrials(request, err);
    if (!runs.failure.empty()) {
        err << "microsteer-cli trials: " << runs.failure << "\n";
        return 1;
    }
    if (p.given("csv"))
        writeCsv(p.get("csv"), runs.results);
    const TrialSummary s = pipeline::summarize(request.config, runs.results, runs.latencies_ms);

    if (p.given("json")) {
        printJsonSummary(out, request, s);
        return 0;
    }
    printSummaryTable(out, request, s);
    printTrialNotes(out, request.config, runs.results);
    return 0;
}

}  // namespace microsteer::cli
