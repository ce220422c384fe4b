// microsteer-cli detect: runs the blob detector (and optionally the linker) over a video file,
// an image sequence, a folder of images or a list of images, and writes one CSV row per
// detection.

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ArgParser.h"
#include "Commands.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/MultiObjectTracker.h"

namespace microsteer::cli {

namespace {

using vision::BlobDetector;
using vision::Channel;
using vision::Detection;
using vision::DetectorSettings;
using vision::MultiObjectTracker;
using vision::Polarity;

// One frame after another from a video, a printf pattern, a folder or a list of files.
class FrameReader {
  public:
    explicit FrameReader(const std::vector<std::string>& inputs) {
        namespace fs = std::filesystem;
        if (inputs.size() > 1) {
            files_ = inputs;
        } else if (fs::is_directory(inputs[0])) {
            for (const auto& e : fs::directory_iterator(inputs[0])) {
                if (!e.is_regular_file())
                    continue;
                std::string ext = e.path().extension().string();
                std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
                if (ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" ||
                    ext == ".jpeg" || ext == ".bmp" || ext == ".pgm") {
                    files_.push_back(e.path().string());
                }
            }
            std::sort(files_.begin(), files_.end());
            if (files_.empty()) {
                throw std::runtime_error("no images (png, tif, jpg, bmp, pgm) in folder '" +
                                         inputs[0] + "'");
            }
        } else if (inputs[0].find('%') != std::string::npos) {
            // printf-style pattern: frames from index 0 (or 1) until the first missing file.
            for (int start : {0, 1}) {
                for (int i = start;; ++i) {
                    char name[4096];
                    std::snprintf(name, sizeof name, inputs[0].c_str(), i);
                    if (!fs::exists(name))
                        break;
                    files_.emplace_back(name);
                }
                if (!files_.empty())
                    break;
            }
            if (files_.empty()) {
                throw std::runtime_error("no file matches the pattern '" + inputs[0] + "'");
            }
        } else if (isImageFile(inputs[0])) {
            files_ = inputs;
        } else {
            video_ = std::make_unique<cv::VideoCapture>(inputs[0]);
            if (!video_->isOpened()) {
                throw std::runtime_error("cannot open '" + inputs[0] +
                                         "' as a video or an image; check the path and format");
            }
            fps_ = video_->get(cv::CAP_PROP_FPS);
        }
    }

    // Returns false at the end.
    bool next(cv::Mat& image, double& time_s) {
        if (video_) {
            if (!video_->read(image) || image.empty())
                return false;
            time_s = fps_ > 0 ? index_ / fps_ : static_cast<double>(index_);
            ++index_;
            return true;
        }
        if (index_ >= files_.size())
            return false;
        const std::string& name = files_[index_];
        image = cv::imread(name, cv::IMREAD_UNCHANGED);
        if (image.empty())
            throw std::runtime_error("cannot read image '" + name + "'");
        time_s = static_cast<double>(index_);
        ++index_;
        return true;
    }

  private:
    static bool isImageFile(const std::string& path) {
        return std::filesystem::is_regular_file(path) && cv::haveImageReader(path);
    }

    std::vector<std::string> files_;
    std::unique_ptr<cv::VideoCapture> video_;
    double fps_{0.0};
    std::size_t index_{0};
};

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

}  // namespace

int detectCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("detect", "find (and optionally link) the particles in a video or image sequence");
    p.positional("INPUT",
                 "a video file, a printf-style image pattern (frame_%04d.png), a folder of "
                 "images, or several image files")
        .restPositionals("MORE", "further image files (INPUT is then the first of a list)")
        .option("polarity", "dark|bright|auto", "objects darker or brighter than the background",
                "dark")
        .option("diameter-px", "D", "expected object diameter in pixels", "13.6")
        .option("channel", "gray|red|green|blue", "plane of a colour frame to use", "gray")
        .option("refine", "radial|centroid",
                "sub-pixel centre: radial symmetry (robots, rings) or masked centroid (small "
                "crowded particles, as trackpy)",
                "radial")
        .option("threshold", "T", "manual threshold on the flattened signal (intensity units)")
        .option("threshold-sigma", "K", "automatic threshold in robust noise sigmas", "5")
        .option("min-mass", "M", "reject detections with less integrated signal", "0")
        .option("separation-px", "S", "minimum distance between detections (default: D)")
        .flag("link", "link detections into trajectories (adds the particle column)")
        .option("search-range-px", "R", "largest displacement between frames when linking", "5")
        .option("memory", "N", "frames a particle may vanish and keep its identity", "3")
        .flag("predict", "use a constant-velocity prediction when linking (swimmers)")
        .option("out", "FILE", "CSV file to write (frame,[particle,]x,y,mass,size,ecc)");
    if (!p.parse(args, out))
        return 0;

    DetectorSettings s;
    s.polarity = parsePolarity(p.get("polarity"));
    s.channel = parseChannel(p.get("channel"));
    s.refinement = parseRefinement(p.get("refine"));
    const double diameter = p.getDouble("diameter-px");
    if (!(diameter > 1.0))
        throw UsageError("--diameter-px must be more than 1 pixel");
    s.diameter_px = diameter;
    if (p.given("threshold"))
        s.threshold = p.getDouble("threshold");
    s.threshold_sigma = p.getDouble("threshold-sigma");
    s.min_mass = p.getDouble("min-mass");
    if (p.given("separation-px"))
        s.min_separation_px = p.getDouble("separation-px");
    const bool link = p.has("link") && p.given("link");
    vision::MultiObjectTrackerSettings ls;
    ls.search_range_px = p.getDouble("search-range-px");
    ls.memory_frames = static_cast<int>(p.getInt("memory"));
    ls.predict_velocity = p.given("predict");
    if (!(ls.search_range_px > 0.0))
        throw UsageError("--search-range-px must be positive");
    if (ls.memory_frames < 0)
        throw UsageError("--memory must be 0 or more");
    const std::string out_path = p.get("out");

    std::vector<std::string> inputs{p.get("INPUT")};
    inputs.insert(inputs.end(), p.rest().begin(), p.rest().end());
    FrameReader reader(inputs);

    std::ofstream csv(out_path);
    if (!csv) {
        err << "microsteer-cli detect: cannot write '" << out_path << "'\n";
        return 1;
    }
    csv << (link ? "frame,particle,x,y,mass,size,ecc\n" : "frame,x,y,mass,size,ecc\n");
    csv << std::fixed << std::setprecision(4);

    BlobDetector detector(s);
    MultiObjectTracker linker(ls);
    std::vector<Detection> dets;
    cv::Mat image;
    double time_s = 0.0;
    int frame = 0;
    std::size_t total = 0;
    double detect_s = 0.0;
    while (reader.next(image, time_s)) {
        const auto t0 = std::chrono::steady_clock::now();
        if (auto r = detector.detect(image, dets); !r) {
            err << "microsteer-cli detect: frame " << frame << ": " << r.error().message << "\n";
            return 1;
        }
        if (link)
            linker.update(dets, time_s);
        detect_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto ids = linker.detectionIds();
        for (std::size_t i = 0; i < dets.size(); ++i) {
            const Detection& d = dets[i];
            csv << frame << ',';
            if (link)
                csv << ids[i] << ',';
            csv << d.position_px.x << ',' << d.position_px.y << ',' << d.mass << ',' << d.size_px
                << ',' << d.eccentricity << '\n';
        }
        out << "frame " << frame << ": " << dets.size() << " detections (" << detector.lastCandidateCount() << " candidates)\n";
        total += dets.size();
        ++frame;
    }
    if (frame == 0) {
        err << "microsteer-cli detect: no frames in the input\n";
        return 1;
    }
    out << frame << " frames, " << total << " detections, " << std::setprecision(3) << std::fixed
        << 1e3 * detect_s / frame << " ms per frame (detection" << (link ? " + linking" : "")
        << ")\n";
    return csv ? 0 : 1;
}

}  // namespace microsteer::cli
