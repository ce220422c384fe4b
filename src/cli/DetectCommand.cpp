// microsteer-cli detect: runs the blob detector (and optionally the linker) over the frames an
// opener gives (DetectCommand.h), and writes one CSV row per detection. --auto estimates the
// settings from the first frame and prints the flags it chose; --polarity auto says which
// polarity it decided.

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ArgParser.h"
#include "DetectCommand.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/MultiObjectTracker.h"
#include "microsteer/vision/SettingsEstimator.h"

namespace microsteer::cli {

namespace {

using vision::BlobDetector;
using vision::Channel;
using vision::Detection;
using vision::DetectorSettings;
using vision::MultiObjectTracker;
using vision::Polarity;

Polarity parsePolarity(const std::string& v) {
    if (v == "dark")
        return Polarity::Dark;
    if (v == "bright")
        return Polarity::Bright;
    if (v == "auto")
        return Polarity::Auto;
    throw UsageError("--polarity must be dark, bright or auto, not '" + v + "'");
}

Channel parseChannel(const std::string& v) {
    if (v == "gray" || v == "grey")
        return Channel::Gray;
    if (v == "red")
        return Channel::Red;
    if (v == "green")
        return Channel::Green;
    if (v == "blue")
        return Channel::Blue;
    throw UsageError("--channel must be gray, red, green or blue, not '" + v + "'");
}

vision::Refinement parseRefinement(const std::string& v) {
    if (v == "radial")
        return vision::Refinement::RadialSymmetry;
    if (v == "centroid")
        return vision::Refinement::MaskedCentroid;
    throw UsageError("--refine must be radial or centroid, not '" + v + "'");
}

void declareOptions(ArgParser& p) {
    p.positional("INPUT",
                 "a video file, a printf-style image pattern (frame_%04d.png), a folder of "
                 "images, several image files (a multi-page TIFF gives one frame per page), or a "
                 "microsteer recording (its .json sidecar, stem or a video of it)")
        .restPositionals("MORE", "further image files (INPUT is then the first of a list)")
        .flag("auto",
              "estimate channel, polarity, diameter, refinement and threshold from the first "
              "frame and print the flags chosen; flags given as well override the estimate")
        .option("polarity", "dark|bright|auto",
                "objects darker or brighter than the background; auto decides from each frame",
                "dark")
        .option("diameter-px", "D", "expected object diameter in pixels", "13.6")
        .option("channel", "gray|red|green|blue", "plane of a colour frame to use", "gray")
        .option("refine", "radial|centroid",
                "sub-pixel centre: radial symmetry (robots, rings) or masked centroid (small "
                "crowded particles, as trackpy)",
                "radial")
        .option("annulus", "IN,OUT",
                "radial symmetry: use the gradients between these fractions of D from the centre "
                "(ring beads: the ring)",
                "0,0.75")
        .option("threshold", "T", "manual threshold on the flattened signal (intensity units)")
        .option("threshold-sigma", "K", "automatic threshold in robust noise sigmas", "5")
        .option("min-mass", "M", "reject detections with less integrated signal", "0")
        .option("separation-px", "S", "minimum distance between detections (default: D)")
        .option("min-diameter-px", "A", "smallest accepted object (default 0.4 D)")
        .option("max-diameter-px", "B", "largest accepted object (default 2 D)")
        .flag("link", "link detections into trajectories (adds the particle column)")
        .option("search-range-px", "R", "largest displacement between frames when linking", "5")
        .option("memory", "N", "frames a particle may vanish and keep its identity", "3")
        .flag("predict", "use a constant-velocity prediction when linking (swimmers)")
        .flag("quiet", "no line per frame")
        .option("out", "FILE", "CSV file to write (frame,[particle,]x,y,mass,size,ecc)");
}

// The flags in `p` onto `s`: all of them (defaults included), or with `only_given` just those
// the user wrote (after --auto, whose estimate they override).
void applyFlags(const ArgParser& p, bool only_given, DetectorSettings& s) {
    const auto use = [&](const char* name) { return only_given ? p.given(name) : p.has(name); };
    if (use("polarity"))
        s.polarity = parsePolarity(p.get("polarity"));
    if (use("channel"))
        s.channel = parseChannel(p.get("channel"));
    if (use("refine"))
        s.refinement = parseRefinement(p.get("refine"));
    if (use("diameter-px")) {
        const double diameter = p.getDouble("diameter-px");
        if (!(diameter > 1.0))
            throw UsageError("--diameter-px must be more than 1 pixel");
        s.diameter_px = diameter;
        s.diameter_um = diameter * s.um_per_px;
    }
    if (use("annulus")) {
        const auto [inner, outer] = parsePair(p.get("annulus"), "--annulus");
        if (!(inner >= 0.0 && outer > inner && outer <= 2.0))
            throw UsageError("--annulus must be IN,OUT with 0 <= IN < OUT <= 2 (fractions of D)");
        s.radial_inner_fraction = inner;
        s.radial_outer_fraction = outer;
    }
    if (p.given("threshold"))
        s.threshold = p.getDouble("threshold");
    if (use("threshold-sigma")) {
        s.threshold_sigma = p.getDouble("threshold-sigma");
        if (!(s.threshold_sigma > 0.0))
            throw UsageError("--threshold-sigma must be positive");
    }
    if (use("min-mass"))
        s.min_mass = p.getDouble("min-mass");
    if (p.given("separation-px"))
        s.min_separation_px = p.getDouble("separation-px");
    if (p.given("min-diameter-px"))
        s.min_diameter_um = p.getDouble("min-diameter-px") * s.um_per_px;
    if (p.given("max-diameter-px"))
        s.max_diameter_um = p.getDouble("max-diameter-px") * s.um_per_px;
}

const char* polarityName(Polarity p) {
    return p == Polarity::Dark ? "dark" : p == Polarity::Bright ? "bright" : "auto";
}

// Prints what --polarity auto decided: on the first frame, and whenever it changes.
class PolarityReport {
  public:
    void frame(int index, const BlobDetector& detector, std::ostream& out) {
        const Polarity p = detector.lastPolarity();
        (p == Polarity::Dark ? dark_ : bright_) += 1;
        if (index > 0 && p == last_)
            return;
        const auto& bg = detector.lastBackground();
        const double chosen = p == Polarity::Dark ? bg.darkTailMoment() : bg.brightTailMoment();
        const double other = p == Polarity::Dark ? bg.brightTailMoment() : bg.darkTailMoment();
        out << "polarity auto: " << polarityName(p) << (index == 0 ? " on frame " : " from frame ")
            << index << " (the " << polarityName(p) << " side's strong deviations have ";
        if (other > 0.0 && chosen / other < 100.0)
            out << std::setprecision(2) << std::fixed << chosen / other << "x";
        else
            out << "over 100x";
        out << " the third moment of the other side's)\n";
        last_ = p;
    }
    void summary(std::ostream& out) const {
        out << "polarity auto: dark on " << dark_ << " frames, bright on " << bright_ << "\n";
    }

  private:
    Polarity last_{Polarity::Auto};
    int dark_{0};
    int bright_{0};
};

struct DetectRun {
    DetectorSettings settings;
    bool link{false};
    bool quiet{false};
    vision::MultiObjectTrackerSettings linking;
    std::string out_path;
};

// --auto: the estimate from the first frame, then the flags the user gave on top of it.
DetectorSettings automaticSettings(const ArgParser& p, const cv::Mat& first, std::ostream& out) {
    DetectorSettings base;
    if (p.given("channel"))
        base.channel = parseChannel(p.get("channel"));
    Result<vision::SettingsEstimate> e =
        vision::estimateDetectorSettings(first, base, p.given("channel"));
    if (!e)
        throw std::runtime_error("--auto: " + e.error().message);
    out << "--auto from frame 0: " << e.value().flags() << "\n  (" << e.value().summary() << ")\n";
    DetectorSettings s = e.value().settings;
    applyFlags(p, true, s);
    if (vision::toDetectFlags(s) != e.value().flags())
        out << "settings (with the flags given): " << vision::toDetectFlags(s) << "\n";
    return s;
}

int detectFrames(DetectRun& run, DetectFrames& input, const ArgParser& p, std::ostream& out,
                 std::ostream& err) {
    std::ofstream csv(run.out_path);
    if (!csv) {
        err << "microsteer-cli detect: cannot write '" << run.out_path << "'\n";
        return 1;
    }
    csv << (run.link ? "frame,particle,x,y,mass,size,ecc\n" : "frame,x,y,mass,size,ecc\n");
    csv << std::fixed << std::setprecision(4);
    std::optional<BlobDetector> detector;
    MultiObjectTracker linker(run.linking);
    PolarityReport polarity;
    std::vector<Detection> dets;
    cv::Mat image;
    double time_s = 0.0;
    int frame = 0;
    std::size_t total = 0;
    double detect_s = 0.0;
    while (input.next(image, time_s)) {
        if (!detector) {
            if (p.given("auto"))
                run.settings = automaticSettings(p, image, out);
            detector.emplace(run.settings);
        }
        const auto t0 = std::chrono::steady_clock::now();
        if (auto r = detector->detect(image, dets); !r) {
            err << "microsteer-cli detect: frame " << frame << ": " << r.error().message << "\n";
            return 1;
        }
        input.dropMasked(dets, 0.5 * detector->diameter_px());
        if (run.link)
            linker.update(dets, time_s);
        detect_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (run.settings.polarity == Polarity::Auto)
            polarity.frame(frame, *detector, out);
        const auto ids = linker.detectionIds();
        for (std::size_t i = 0; i < dets.size(); ++i) {
            const Detection& d = dets[i];
            csv << frame << ',';
            if (run.link)
                csv << ids[i] << ',';
            csv << d.position_px.x << ',' << d.position_px.y << ',' << d.mass << ',' << d.size_px
                << ',' << d.eccentricity << '\n';
        }
        if (!run.quiet) {
            out << "frame " << frame << ": " << dets.size() << " detections ("
                << detector->lastCandidateCount() << " candidates)\n";
        }
        total += dets.size();
        ++frame;
    }
    if (frame == 0) {
        err << "microsteer-cli detect: no frames in the input\n";
        return 1;
    }
    if (run.settings.polarity == Polarity::Auto)
        polarity.summary(out);
    out << frame << " frames, " << total << " detections, " << std::setprecision(3) << std::fixed
        << 1e3 * detect_s / frame << " ms per frame (detection" << (run.link ? " + linking" : "")
        << ")\n";
    return csv ? 0 : 1;
}

}  // namespace

int detectWith(const CommandArgs& args, std::ostream& out, std::ostream& err,
               const DetectFramesOpener& open) {
    ArgParser p("detect", "find (and optionally link) the particles in a video or image sequence");
    declareOptions(p);
    if (!p.parse(args, out))
        return 0;

    DetectRun run;
    applyFlags(p, false, run.settings);
    run.link = p.given("link");
    run.quiet = p.given("quiet");
    run.linking.search_range_px = p.getDouble("search-range-px");
    run.linking.memory_frames = static_cast<int>(p.getInt("memory"));
    run.linking.predict_velocity = p.given("predict");
    if (!(run.linking.search_range_px > 0.0))
        throw UsageError("--search-range-px must be positive");
    if (run.linking.memory_frames < 0)
        throw UsageError("--memory must be 0 or more");
    run.out_path = p.get("out");

    std::vector<std::string> inputs{p.get("INPUT")};
    inputs.insert(inputs.end(), p.rest().begin(), p.rest().end());
    std::unique_ptr<DetectFrames> input = open(inputs, out);
    if (!input)
        throw NeedsFullCli();
    return detectFrames(run, *input, p, out, err);
}

}  // namespace microsteer::cli
