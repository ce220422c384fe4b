// microsteer-cli realism: the realism figures of docs/simulation.md ("Realistic frames"). The
// background's spatial power spectrum and the bead's radial profile, measured the same way on
// the real bright-field frames (with trackpy's reference positions) and on simulated frames of
// both world presets (with their ground truth); optionally a real frame and a realistic one as
// PNGs for the docs.

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ArgParser.h"
#include "Commands.h"
#include "microsteer/sim/RealismMetrics.h"
#include "microsteer/sim/SimulatedRig.h"
#include "microsteer/sim/WorldPreset.h"

namespace microsteer::cli {

namespace {

namespace fs = std::filesystem;

// The real set's own numbers (its README): 2.12 um colloids at 0.1519 um/px.
constexpr double kRealBeadRadius_um = 1.06;
constexpr double kRealUmPerPx = 0.1519;
constexpr double kClearanceRadii = 3.5;  // a tile keeps this many radii from every particle

struct Measured {
    sim::BackgroundSpectrum spectrum;
    sim::RadialProfile profile;
    int frames{0};
};

// frame -> particle positions, from reference_trackpy_brightfield_ring.csv.
std::map<int, std::vector<PixelVec>> readReference(const fs::path& csv) {
    std::ifstream in(csv);
    if (!in)
        throw std::runtime_error("cannot read " + csv.string());
    std::map<int, std::vector<PixelVec>> by_frame;
    std::string line;
    std::getline(in, line);  // header: frame,particle,x,y,r
    while (std::getline(in, line)) {
        std::stringstream s(line);
        std::string field;
        std::vector<double> v;
        while (std::getline(s, field, ','))
            v.push_back(std::stod(field));
        if (v.size() >= 4)
            by_frame[static_cast<int>(v[0])].push_back(PixelVec{v[2], v[3]});
    }
    return by_frame;
}

void measureReal(const fs::path& dir, int frames, Measured& m) {
    const auto reference = readReference(dir / "reference_trackpy_brightfield_ring.csv");
    const double radius_px = kRealBeadRadius_um / kRealUmPerPx;
    for (int i = 0; i < frames; ++i) {
        std::ostringstream name;
        name << "bf_" << std::setw(4) << std::setfill('0') << i << ".png";
        const cv::Mat image = cv::imread((dir / name.str()).string(), cv::IMREAD_GRAYSCALE);
        const auto positions = reference.find(i);
        if (image.empty() || positions == reference.end())
            break;
        m.spectrum.add(image, positions->second, kClearanceRadii * radius_px);
        for (PixelVec p : positions->second)
            m.profile.add(image, p, radius_px);
        ++m.frames;
    }
}

// Frames of the preset, one a second of simulated time, and the last one for the PNG.
cv::Mat measureSimulated(sim::WorldPreset preset, std::uint64_t seed, int frames, Measured& m) {
    sim::SimulationSettings s;
    sim::applyWorldPreset(preset, s);
    s.seed = seed;
    sim::SimulatedRig rig = sim::makeSimulatedRig(s);
    const double radius_px = s.bead_radius_um / s.um_per_px;
    const int frames_per_sample = static_cast<int>(s.fps);
    cv::Mat last;
    for (int i = 0; i < frames * frames_per_sample; ++i) {
        Result<camera::FramePtr> f = rig.camera->grab(std::chrono::milliseconds(1000));
        if (!f)
            throw std::runtime_error("simulated microscope: " + f.error().message);
        if ((i + 1) % frames_per_sample != 0)
            continue;
        std::vector<PixelVec> beads;
        for (const ParticleTruth& p : (*f)->ground_truth->particles) {
            if (p.kind != ParticleKind::Debris)
                beads.push_back(s.imageToLab().toPixels(p.position_um));
        }
        // Debris is part of the background, as the real sample's dirt is.
        m.spectrum.add((*f)->image, beads, kClearanceRadii * radius_px);
        for (PixelVec p : beads)
            m.profile.add((*f)->image, p, radius_px);
        ++m.frames;
        last = (*f)->image;
    }
    return last;
}

// The centre `side_px` square (the robot starts at the centre), in 8 bits.
cv::Mat centreCrop8(const cv::Mat& image, int side_px) {
    const int w = std::min(side_px, image.cols);
    const int h = std::min(side_px, image.rows);
    const cv::Mat crop = image(cv::Rect((image.cols - w) / 2, (image.rows - h) / 2, w, h));
    cv::Mat out = crop.clone();
    if (image.depth() == CV_16U)
        crop.convertTo(out, CV_8U, 255.0 / 4095.0);
    return out;
}

void writePng(const fs::path& path, const cv::Mat& image) {
    if (!cv::imwrite(path.string(), image))
        throw std::runtime_error("cannot write " + path.string());
}

// Real frame | realistic crop of the same size, with a white gap: the figure of the docs.
cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right) {
    constexpr int kGap_px = 8;
    cv::Mat both(std::max(left.rows, right.rows), left.cols + kGap_px + right.cols, CV_8UC1,
                 cv::Scalar(255));
    left.copyTo(both(cv::Rect(0, 0, left.cols, left.rows)));
    right.copyTo(both(cv::Rect(left.cols + kGap_px, 0, right.cols, right.rows)));
    return both;
}

void printTables(std::ostream& out, const Measured& real, const Measured& clean,
                 const Measured& realistic) {
    out << "background power spectrum (relative intensity, x1e-6 per frequency sample)\n"
        << "| cycles/px | real | sim default | sim realistic |\n| --- | --- | --- | --- |\n";
    const std::vector<double>& edges = real.spectrum.edges();
    const auto pr = real.spectrum.power();
    const auto pc = clean.spectrum.power();
    const auto pz = realistic.spectrum.power();
    out << std::fixed;
    for (std::size_t i = 0; i < pr.size(); ++i) {
        out << "| " << std::setprecision(4) << edges[i] << "–" << edges[i + 1] << " | "
            << std::setprecision(2) << pr[i] * 1e6 << " | " << pc[i] * 1e6 << " | " << pz[i] * 1e6
            << " |\n";
    }
    out << "| relative rms (%) | " << std::setprecision(3) << 100 * real.spectrum.relativeRms()
        << " | " << 100 * clean.spectrum.relativeRms() << " | "
        << 100 * realistic.spectrum.relativeRms() << " |\n"
        << "| tiles (frames) | " << real.spectrum.tiles() << " (" << real.frames << ") | "
        << clean.spectrum.tiles() << " (" << clean.frames << ") | " << realistic.spectrum.tiles()
        << " (" << realistic.frames << ") |\n\n";
    out << "bead radial profile (intensity / local background)\n"
        << "| rho / radius | real | sim default | sim realistic |\n| --- | --- | --- | --- |\n";
    const auto qr = real.profile.profile();
    const auto qc = clean.profile.profile();
    const auto qz = realistic.profile.profile();
    for (std::size_t i = 0; i < qr.size(); ++i) {
        out << "| " << std::setprecision(3) << i * real.profile.step() << " | " << qr[i] << " | "
            << qc[i] << " | " << qz[i] << " |\n";
    }
    out << "| beads | " << real.profile.beads() << " | " << clean.profile.beads() << " | "
        << realistic.profile.beads() << " |\n";
}

}  // namespace

int realismCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("realism",
                "Measures the background's spatial power spectrum and the bead's radial\n"
                "profile on real bright-field frames (a folder with bf_NNNN.png and trackpy's\n"
                "reference_trackpy_brightfield_ring.csv) and on simulated frames of the default\n"
                "and the realistic world, and prints them side by side (docs/simulation.md).");
    p.option("real", "DIR",
             "the real bright-field folder (default: $MICROSTEER_REAL_DATA/brightfield)")
        .option("frames", "N", "frames of each kind (simulated: one per simulated second)", "10")
        .option("seed", "S", "seed of the simulated worlds", "1")
        .option("images-out", "DIR",
                "write real.png, centre crops of its size (sim_default.png, sim_realistic.png)\n"
                "and real_vs_realistic.png (the two side by side)");
    if (!p.parse(args, out))
        return 0;
    fs::path dir;
    if (const auto given = p.find("real")) {
        dir = *given;
    } else if (const char* env = std::getenv("MICROSTEER_REAL_DATA")) {
        dir = fs::path(env) / "brightfield";
    } else {
        throw UsageError("realism: --real DIR is needed (or MICROSTEER_REAL_DATA)");
    }
    const long long frames = p.getInt("frames");
    if (frames < 1 || frames > 1000)
        throw UsageError("realism: --frames must be in 1..1000");
    const long long seed = p.getInt("seed");
    if (seed < 0)
        throw UsageError("realism: --seed must be non-negative");

    Measured real;
    measureReal(dir, static_cast<int>(frames), real);
    if (real.frames == 0) {
        err << "microsteer-cli realism: no bf_0000.png with reference positions in " << dir << "\n";
        return 1;
    }
    Measured clean;
    Measured realistic;
    const auto s = static_cast<std::uint64_t>(seed);
    const cv::Mat clean_frame =
        measureSimulated(sim::WorldPreset::Default, s, static_cast<int>(frames), clean);
    const cv::Mat realistic_frame =
        measureSimulated(sim::WorldPreset::Realistic, s, static_cast<int>(frames), realistic);
    printTables(out, real, clean, realistic);
    if (const auto images = p.find("images-out")) {
        fs::create_directories(*images);
        const cv::Mat first = cv::imread((dir / "bf_0000.png").string(), cv::IMREAD_GRAYSCALE);
        // Crops of the real frame's size: both show beads of about 7 px radius.
        const int side = std::max(first.cols, first.rows);
        const cv::Mat realistic_crop = centreCrop8(realistic_frame, side);
        writePng(fs::path(*images) / "real.png", first);
        writePng(fs::path(*images) / "sim_default.png", centreCrop8(clean_frame, side));
        writePng(fs::path(*images) / "sim_realistic.png", realistic_crop);
        writePng(fs::path(*images) / "real_vs_realistic.png", sideBySide(first, realistic_crop));
    }
    return 0;
}

}  // namespace microsteer::cli
