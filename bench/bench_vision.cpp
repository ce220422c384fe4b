// Speed of the vision part: ROI tracking of the selected robot (on the critical path), full-frame
// detection of a large simulated frame, and, on the real bulk_water frames, our detector against
// a tuned cv::SimpleBlobDetector in the same run (with their recall of trackpy's well-focused
// particles as counters), the same frames as 12-bit camera data, and the cost of estimating
// settings from one frame. Everything on one core (cv::setNumThreads(1)).

#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "microsteer/core/GroundTruth.h"
#include "microsteer/sim/BrightFieldRenderer.h"
#include "microsteer/sim/SimulationSettings.h"
#include "microsteer/vision/BlobDetector.h"
#include "microsteer/vision/RobotTracker.h"
#include "microsteer/vision/SettingsEstimator.h"

namespace {

using namespace microsteer;
using namespace microsteer::vision;

// A simulated frame with a grid of beads (one every 150 px), the robot at the centre.
cv::Mat simulatedFrame(int width, int height, PixelVec& robot_px) {
    sim::SimulationSettings s;
    s.width_px = width;
    s.height_px = height;
    const ImageToLab geo = s.imageToLab();
    sim::BrightFieldRenderer renderer(s);
    GroundTruth truth;
    robot_px = PixelVec{width / 2.0 + 0.3, height / 2.0 - 0.2};
    for (int y = 75; y < height; y += 150) {
        for (int x = 75; x < width; x += 150) {
            ParticleTruth p;
            p.id = static_cast<int>(truth.particles.size()) + 1;
            p.kind = ParticleKind::OtherSwimmer;
            p.position_um = geo.toLab(PixelVec{x + 0.37, y - 0.21});
            p.radius_um = 2.35;
            truth.particles.push_back(p);
        }
    }
    ParticleTruth robot;
    robot.position_um = geo.toLab(robot_px);
    robot.radius_um = 2.35;
    truth.particles.push_back(robot);
    cv::Mat image;
    renderer.render(truth, image);
    return image;
}

void BM_RoiTracking(benchmark::State& state) {
    cv::setNumThreads(1);
    PixelVec robot;
    const cv::Mat image =
        simulatedFrame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), robot);
    RobotTracker tracker{DetectorSettings{}};
    tracker.selectAt(robot);
    double t = 0.0;
    long tracking = 0;
    for (auto _ : state) {
        const TrackUpdate u = tracker.update(image, t);
        t += 1.0 / 30.0;
        tracking += u.status == TrackStatus::Tracking ? 1 : 0;
        benchmark::DoNotOptimize(u);
    }
    state.counters["tracking_fraction"] =
        static_cast<double>(tracking) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RoiTracking)->Args({1280, 1024})->Args({2048, 1536})->Unit(benchmark::kMicrosecond);

// The memory floor of one frame: one memcpy of its pixels, timed in the same iteration as the
// detection it is compared with, so the ratio holds however loaded the machine is.
class MemoryPassRatio {
  public:
    explicit MemoryPassRatio(const cv::Mat& image) : copy_(image.total() * image.elemSize()) {
        detect_s_.reserve(1 << 16);
        memcpy_s_.reserve(1 << 16);
    }
    // Times one memcpy of `copied` (a frame of the same size), then `detect()`; returns the
    // detection's seconds.
    template <class Detect>
    double time(const cv::Mat& copied, Detect&& detect) {
        using Clock = std::chrono::steady_clock;
        const auto t0 = Clock::now();
        std::memcpy(copy_.data(), copied.data, copy_.size());
        benchmark::ClobberMemory();
        const auto t1 = Clock::now();
        detect();
        const auto t2 = Clock::now();
        const double m = std::chrono::duration<double>(t1 - t0).count();
        const double d = std::chrono::duration<double>(t2 - t1).count();
        if (memcpy_s_.size() < memcpy_s_.capacity()) {
            memcpy_s_.push_back(m);
            detect_s_.push_back(d);
        }
        return d;
    }
    // Medians of both, and their ratio, as counters.
    void report(benchmark::State& state) {
        const auto median = [](std::vector<double>& v) {
            std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2),
                             v.end());
            return v[v.size() / 2];
        };
        if (memcpy_s_.empty())
            return;
        const double m = median(memcpy_s_);
        const double d = median(detect_s_);
        state.counters["memcpy_ms"] = 1e3 * m;
        state.counters["detect_ms"] = 1e3 * d;
        state.counters["x_memcpy"] = d / m;
    }

  private:
    std::vector<unsigned char> copy_;
    std::vector<double> detect_s_;
    std::vector<double> memcpy_s_;
};

// The last level cache in bytes: the highest level sysfs lists for cpu0, else what the C
// library reads from cpuid, else 32 MiB.
std::size_t lastLevelCacheBytes() {
    std::size_t best = 0;
    int best_level = 0;
    const std::filesystem::path dir = "/sys/devices/system/cpu/cpu0/cache";
    for (int i = 0; i < 16; ++i) {
        const std::filesystem::path index = dir / ("index" + std::to_string(i));
        std::ifstream level_in(index / "level");
        std::ifstream size_in(index / "size");
        int level = 0;
        std::size_t size = 0;
        std::string unit;
        if (!(level_in >> level) || !(size_in >> size))
            continue;
        size_in >> unit;
        size *= unit == "K" ? 1024 : unit == "M" ? 1024 * 1024 : 1;
        if (level >= best_level) {
            best_level = level;
            best = size;
        }
    }
    if (best == 0) {
        for (const int name : {_SC_LEVEL3_CACHE_SIZE, _SC_LEVEL2_CACHE_SIZE}) {
            const long v = sysconf(name);
            if (v > 0) {
                best = static_cast<std::size_t>(v);
                break;
            }
        }
    }
    return best > 0 ? best : std::size_t{32} << 20;
}

// Copies of one frame, each its own buffer, 2 × the last level cache (at least 256 MiB) in all:
// taken in turn, each was last touched a whole cache's worth of other frames ago, so it comes
// from memory as a camera's DMA buffer does.
class ColdFrames {
  public:
    explicit ColdFrames(const cv::Mat& image) : cache_bytes_(lastLevelCacheBytes()) {
        const std::size_t frame = image.total() * image.elemSize();
        const std::size_t total = std::max(2 * cache_bytes_, std::size_t{256} << 20);
        const std::size_t n = std::max<std::size_t>(4, 2 * ((total / frame + 1) / 2 + 1));
        frames_.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
            frames_.push_back(image.clone());
    }
    // The next frame (cyclically); an even count, so memcpy and detection alternate
    // between their own halves and never read a frame the other just read.
    const cv::Mat& next() {
        const cv::Mat& f = frames_[next_];
        next_ = (next_ + 1) % frames_.size();
        return f;
    }
    void report(benchmark::State& state) const {
        state.counters["llc_MiB"] = static_cast<double>(cache_bytes_) / (1 << 20);
        state.counters["frames_rotated"] = static_cast<double>(frames_.size());
    }

  private:
    std::size_t cache_bytes_;
    std::vector<cv::Mat> frames_;
    std::size_t next_{0};
};

// Full-frame detection of a simulated frame; arguments: width, height, threads (1: one band on
// the calling thread; 2: two row bands, one on the detector's persistent worker). Warm: the
// same frame every iteration, in the cache (the memcpy too: the optimistic floor). Cold (`cold`
// true): memcpy and detection each read a frame that is not in the cache (ColdFrames), as a
// frame fresh from the camera is.
void fullFrameDetection(benchmark::State& state, bool cold) {
    cv::setNumThreads(1);
    PixelVec robot;
    const cv::Mat image =
        simulatedFrame(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), robot);
    std::unique_ptr<ColdFrames> frames = cold ? std::make_unique<ColdFrames>(image) : nullptr;
    BlobDetector detector{DetectorSettings{}};
    detector.setThreads(static_cast<int>(state.range(2)));
    std::vector<Detection> dets;
    MemoryPassRatio ratio(image);
    for (auto _ : state) {
        const cv::Mat& copied = frames ? frames->next() : image;
        const cv::Mat& detected = frames ? frames->next() : image;
        state.SetIterationTime(ratio.time(copied, [&] {
            if (!detector.detect(detected, dets))
                state.SkipWithError("detect failed");
            benchmark::DoNotOptimize(dets.data());
        }));
    }
    state.counters["detections"] = static_cast<double>(dets.size());
    state.counters["bands"] = detector.lastBands();
    ratio.report(state);
    if (frames)
        frames->report(state);
}

void BM_FullFrameDetection(benchmark::State& state) {
    fullFrameDetection(state, false);
}

void BM_FullFrameDetectionCold(benchmark::State& state) {
    fullFrameDetection(state, true);
}

void fullFrameSizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"w", "h", "threads"});
    for (const int threads : {1, 2}) {
        b->Args({1280, 1024, threads});
        b->Args({2048, 1536, threads});
        b->Args({4096, 3000, threads});
    }
    b->UseManualTime()->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_FullFrameDetection)->Apply(fullFrameSizes);
BENCHMARK(BM_FullFrameDetectionCold)->Apply(fullFrameSizes);

// ---- bulk_water: ours against SimpleBlobDetector --------------------------------------------

struct BulkWater {
    std::vector<cv::Mat> green;  // the green plane of each frame (what both detectors see)
    std::vector<std::vector<PixelVec>> reference;  // walkthrough_filter = 1 rows per frame
};

const BulkWater* bulkWater() {
    static const std::unique_ptr<BulkWater> data = []() -> std::unique_ptr<BulkWater> {
        const char* dir = std::getenv("MICROSTEER_REAL_DATA");
        if (!dir || !*dir)
            return nullptr;
        const std::filesystem::path root = std::filesystem::path(dir) / "bulk_water";
        auto b = std::make_unique<BulkWater>();  // lives for the whole benchmark run
        for (int f = 0; f < 100; ++f) {
            char name[32];
            std::snprintf(name, sizeof name, "bulk_water_%03d.png", f);
            const cv::Mat rgba = cv::imread((root / name).string(), cv::IMREAD_UNCHANGED);
            if (rgba.empty())
                return nullptr;
            cv::Mat g;
            cv::extractChannel(rgba, g, 1);
            b->green.push_back(g);
        }
        b->reference.resize(100);
        std::ifstream in(root / "reference_trackpy_d11_minmass20_link5_mem3.csv");
        std::string line;
        std::getline(in, line);
        while (std::getline(in, line)) {
            std::stringstream ss(line);
            std::vector<double> v;
            std::string cell;
            while (std::getline(ss, cell, ','))
                v.push_back(std::stod(cell));
            if (v.back() > 0.5)
                b->reference[static_cast<std::size_t>(v[0])].push_back({v[2], v[3]});
        }
        return b;
    }();
    return data.get();
}

// Fraction of the reference particles with a detection within 2 px, and the RMS distance.
template <class Points>
void addRecall(const std::vector<PixelVec>& ref, const Points& found, long& hit, long& total,
               double& sum2) {
    for (const PixelVec& r : ref) {
        ++total;
        double best = 4.0;
        for (const PixelVec& p : found)
            best = std::min(best, (p - r).squaredNorm());
        if (best < 4.0) {
            ++hit;
            sum2 += best;
        }
    }
}

DetectorSettings bulkWaterSettings() {
    DetectorSettings s;
    s.polarity = Polarity::Dark;
    s.diameter_px = 11.0;
    s.um_per_px = 1.0 / 2.85;
    s.min_diameter_um = 0.3;
    s.min_separation_px = 7.0;
    s.refinement = Refinement::MaskedCentroid;
    s.threshold_sigma = 4.0;
    return s;
}

void BM_BulkWater_Ours(benchmark::State& state) {
    cv::setNumThreads(1);
    const BulkWater* data = bulkWater();
    if (!data) {
        state.SkipWithError("MICROSTEER_REAL_DATA is not set: skipping the real-data benchmark");
        return;
    }
    BlobDetector detector(bulkWaterSettings());
    std::vector<Detection> dets;
    std::size_t f = 0;
    MemoryPassRatio ratio(data->green[0]);  // every frame has the same size
    for (auto _ : state) {
        state.SetIterationTime(ratio.time(data->green[0], [&] {
            if (!detector.detect(data->green[f], dets))
                state.SkipWithError("detect failed");
            benchmark::DoNotOptimize(dets.data());
        }));
        f = (f + 1) % data->green.size();
    }
    ratio.report(state);
    long hit = 0, total = 0;
    double sum2 = 0.0;
    std::vector<PixelVec> pts;
    for (std::size_t i = 0; i < data->green.size(); ++i) {
        (void)detector.detect(data->green[i], dets);
        pts.clear();
        for (const Detection& d : dets)
            pts.push_back(d.position_px);
        addRecall(data->reference[i], pts, hit, total, sum2);
    }
    state.counters["recall"] = static_cast<double>(hit) / static_cast<double>(total);
    state.counters["rms_px"] = std::sqrt(sum2 / static_cast<double>(hit));
}
BENCHMARK(BM_BulkWater_Ours)->UseManualTime()->Unit(benchmark::kMillisecond);

cv::Ptr<cv::SimpleBlobDetector> tunedSimpleBlobDetector() {
    cv::SimpleBlobDetector::Params p;
    p.filterByColor = true;
    p.blobColor = 0;  // dark on light
    p.minThreshold = 60;
    p.maxThreshold = 200;
    p.thresholdStep = 6;
    p.minRepeatability = 2;
    p.minDistBetweenBlobs = 4;
    p.filterByArea = true;
    p.minArea = 3;
    p.maxArea = 150;
    p.filterByCircularity = false;
    p.filterByConvexity = false;
    p.filterByInertia = true;
    p.minInertiaRatio = 0.3f;
    return cv::SimpleBlobDetector::create(p);
}

void BM_BulkWater_SimpleBlobDetector(benchmark::State& state) {
    cv::setNumThreads(1);
    const BulkWater* data = bulkWater();
    if (!data) {
        state.SkipWithError("MICROSTEER_REAL_DATA is not set: skipping the real-data benchmark");
        return;
    }
    auto sbd = tunedSimpleBlobDetector();
    std::vector<cv::KeyPoint> kps;
    std::size_t f = 0;
    for (auto _ : state) {
        sbd->detect(data->green[f], kps);
        benchmark::DoNotOptimize(kps.data());
        f = (f + 1) % data->green.size();
    }
    long hit = 0, total = 0;
    double sum2 = 0.0;
    std::vector<PixelVec> pts;
    for (std::size_t i = 0; i < data->green.size(); ++i) {
        sbd->detect(data->green[i], kps);
        pts.clear();
        for (const cv::KeyPoint& k : kps)
            pts.push_back({k.pt.x, k.pt.y});
        addRecall(data->reference[i], pts, hit, total, sum2);
    }
    state.counters["recall"] = static_cast<double>(hit) / static_cast<double>(total);
    state.counters["rms_px"] = std::sqrt(sum2 / static_cast<double>(hit));
}
BENCHMARK(BM_BulkWater_SimpleBlobDetector)->Unit(benchmark::kMillisecond);

// The same frames as a 12-bit scientific camera gives them in 16-bit words (docs/tracking.md:
// background ≈ 500 counts, particles ≈ 60 counts from it, 0.7 grey levels of added noise):
// the 16-bit path of the same detector, with the same automatic threshold.
const std::vector<cv::Mat>* bulkWater12Bit() {
    static const std::unique_ptr<std::vector<cv::Mat>> frames = []() {
        auto out = std::make_unique<std::vector<cv::Mat>>();
        const BulkWater* data = bulkWater();
        if (!data)
            return out;
        std::mt19937 rng(1);
        const double gain = 60.0 / 22.0;
        std::normal_distribution<double> noise(0.0, 0.7 * gain);
        for (const cv::Mat& g : data->green) {
            cv::Mat m(g.size(), CV_16UC1);
            for (int y = 0; y < g.rows; ++y)
                for (int x = 0; x < g.cols; ++x)
                    m.at<unsigned short>(y, x) = static_cast<unsigned short>(std::clamp(
                        std::round(500.0 + gain * (g.at<unsigned char>(y, x) - 150.0) + noise(rng)),
                        0.0, 4095.0));
            out->push_back(m);
        }
        return out;
    }();
    return frames.get();
}

void BM_BulkWater12Bit_Ours(benchmark::State& state) {
    cv::setNumThreads(1);
    const BulkWater* data = bulkWater();
    const std::vector<cv::Mat>* frames = bulkWater12Bit();
    if (!data || frames->empty()) {
        state.SkipWithError("MICROSTEER_REAL_DATA is not set: skipping the real-data benchmark");
        return;
    }
    DetectorSettings settings = bulkWaterSettings();
    settings.channel = Channel::Gray;  // the frames are the green plane already
    BlobDetector detector(settings);
    std::vector<Detection> dets;
    std::size_t f = 0;
    for (auto _ : state) {
        if (!detector.detect((*frames)[f], dets))
            state.SkipWithError("detect failed");
        benchmark::DoNotOptimize(dets.data());
        f = (f + 1) % frames->size();
    }
    long hit = 0, total = 0;
    double sum2 = 0.0;
    std::vector<PixelVec> pts;
    for (std::size_t i = 0; i < frames->size(); ++i) {
        (void)detector.detect((*frames)[i], dets);
        pts.clear();
        for (const Detection& d : dets)
            pts.push_back(d.position_px);
        addRecall(data->reference[i], pts, hit, total, sum2);
    }
    state.counters["recall"] = static_cast<double>(hit) / static_cast<double>(total);
    state.counters["rms_px"] = std::sqrt(sum2 / static_cast<double>(hit));
}
BENCHMARK(BM_BulkWater12Bit_Ours)->Unit(benchmark::kMillisecond);

// What --auto and a new source's start-up cost: settings estimated from one frame.
void BM_SettingsFromOneFrame(benchmark::State& state) {
    cv::setNumThreads(1);
    const BulkWater* data = bulkWater();
    if (!data) {
        state.SkipWithError("MICROSTEER_REAL_DATA is not set: skipping the real-data benchmark");
        return;
    }
    for (auto _ : state) {
        Result<SettingsEstimate> e = estimateDetectorSettings(data->green[0]);
        benchmark::DoNotOptimize(e);
    }
}
BENCHMARK(BM_SettingsFromOneFrame)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
