// Recording benchmarks: the recorder (FFmpeg's libraries, one encoder thread per video file)
// against the OpenCV writer the recorder used before (cv::VideoWriter, Motion-JPEG AVI, one
// thread), measured in the same run. Both record 1280x1024 grey frames, annotated plus raw.
//
// BM_Throughput/<writer>: as fast as the writer takes frames (300 frames, the producer waits
//   for room): frames per second of wall time, ms per frame.
// BM_App30fps/<writer>: the app's load for --seconds (default 60): the closed loop on the
//   simulated microscope in real time at 30 fps (1280x1024, a robot steered to a target), a
//   GUI-like painter at 60 Hz, and the recorder on the loop's frame observer. Target: 0 video
//   frames dropped. Counters: frames processed, dropped by the loop, dropped by the recorder,
//   ms per frame on each encoder thread, disk rate.
//
// usage: bench_record [--seconds S] [--folder DIR] [--encoder-threads N] [benchmark flags]

#include <benchmark/benchmark.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <time.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "microsteer/pipeline/ClosedLoop.h"
#include "microsteer/pipeline/Devices.h"
#include "microsteer/pipeline/OverlayBuilder.h"
#include "microsteer/pipeline/SnapshotRecorder.h"
#include "microsteer/record/OverlayPainterCv.h"
#include "microsteer/record/Recorder.h"

namespace {

using namespace microsteer;

double g_seconds = 60.0;
std::filesystem::path g_folder;
int g_encoder_threads = 0;  // RecordingSettings::encoder_threads

constexpr int kWidth = 1280;
constexpr int kHeight = 1024;
constexpr double kFps = 30.0;
constexpr int kParticles = 30;
constexpr int kThroughputFrames = 300;

// Bright-field-like frames: a noisy grey background with dark beads, a few distinct ones so
// the encoder cannot profit from identical frames.
std::vector<cv::Mat> makeFrames(int n) {
    std::mt19937 rng(7);
    std::vector<cv::Mat> frames;
    for (int i = 0; i < n; ++i) {
        cv::Mat img(kHeight, kWidth, CV_8UC1);
        cv::randn(img, 110, 8);
        std::uniform_real_distribution<double> x(20, kWidth - 20), y(20, kHeight - 20);
        for (int p = 0; p < kParticles; ++p) {
            cv::circle(img, cv::Point(int(x(rng)), int(y(rng))), 7, cv::Scalar(40), cv::FILLED,
                       cv::LINE_AA);
        }
        frames.push_back(img);
    }
    return frames;
}

pipeline::LoopSnapshot makeSnapshot(int i, const cv::Mat& image) {
    pipeline::LoopSnapshot snap;
    auto frame = std::make_shared<camera::Frame>();
    frame->image = image;
    frame->sequence = static_cast<std::uint64_t>(i);
    frame->source_time_s = i / kFps;
    snap.frame = frame;
    snap.image_to_lab = ImageToLab(0.345, kHeight);
    auto& t = snap.telemetry;
    t.frame_sequence = frame->sequence;
    t.t_s = frame->source_time_s;
    t.track_state = RobotTrackState::Tracking;
    t.robot_id = 1;
    t.robot_px = {640.0 + 200.0 * std::cos(i * 0.01), 512.0 + 200.0 * std::sin(i * 0.01)};
    t.robot_um = snap.image_to_lab.toLab(t.robot_px);
    t.velocity_um_s = {5.0, 3.0};
    t.has_target = true;
    t.target_um = {300.0, 200.0};
    t.field_on = true;
    t.armed = true;
    t.field_commanded_mT = {2.0, 1.0, 0.5};
    t.mode = "adaptive";
    for (int p = 0; p < kParticles; ++p) {
        snap.particles.push_back({frame->sequence, p, 40.0 * p, 30.0 * p, 900.0, 2.5, 0.1});
    }
    for (int k = 0; k < 120; ++k)
        snap.trail_px.push_back(t.robot_px - PixelVec{k * 1.0, k * 0.5});
    for (int k = 0; k < 20; ++k)
        snap.path_nodes_um.push_back({20.0 + 15.0 * k, 100.0 + 5.0 * k});
    snap.goal_um = snap.path_nodes_um.back();
    snap.simulation = true;
    return snap;
}

// The baseline: the recorder as it was before FFmpeg's libraries, reduced to its video path.
// One thread draws the overlay and writes both files with cv::VideoWriter (OpenCV's own
// Motion-JPEG AVI writer, quality 90; grey raw frames as BGR, which its encoder needs), from
// a bounded queue (90) that drops when full, or, with `wait`, makes the producer wait.
class OpenCvBaselineRecorder {
  public:
    struct Item {
        camera::FramePtr frame;
        std::shared_ptr<const OverlayScene> overlay;
    };

    OpenCvBaselineRecorder(const std::filesystem::path& folder, bool wait) : wait_(wait) {
        const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
        for (auto* w : {&annotated_, &raw_}) {
            const auto path =
                folder / (w == &annotated_ ? "baseline-annotated.avi" : "baseline-raw.avi");
            w->open(path.string(), cv::CAP_OPENCV_MJPEG, fourcc, kFps, {kWidth, kHeight}, true);
            w->set(cv::VIDEOWRITER_PROP_QUALITY, 90);
            paths_.push_back(path);
        }
        thread_ = std::thread([this] { run(); });
    }
    ~OpenCvBaselineRecorder() { stop(); }

    bool ok() const { return annotated_.isOpened() && raw_.isOpened(); }

    void submit(Item item) {
        std::unique_lock lock(mutex_);
        ++submitted_;
        if (wait_) {
            room_.wait(lock, [&] { return queue_.size() < 8; });
        } else if (queue_.size() >= 90) {
            ++dropped_;
            return;
        }
        queue_.push_back(std::move(item));
        wake_.notify_one();
    }

    void stop() {
        {
            std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        wake_.notify_one();
        if (thread_.joinable())
            thread_.join();
        annotated_.release();
        raw_.release();
    }

    std::uint64_t submitted() const { return submitted_; }
    std::uint64_t dropped() const { return dropped_; }
    std::uint64_t written() const { return written_; }
    double msPerFrame() const { return written_ ? encode_ms_ / double(written_) : 0.0; }
    std::uintmax_t bytes() const {
        std::uintmax_t total = 0;
        for (const auto& p : paths_)
            total += std::filesystem::file_size(p);
        return total;
    }
    void removeFiles() const {
        for (const auto& p : paths_)
            std::filesystem::remove(p);
    }

  private:
    void run() {
        record::OverlayPainterCv painter;
        cv::Mat annotated, raw;
        static const OverlayScene kEmpty{};
        while (true) {
            Item item;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
                if (queue_.empty())
                    return;
                item = std::move(queue_.front());
                queue_.pop_front();
                room_.notify_one();
            }
            const auto t0 = SteadyClock::now();
            painter.render(item.frame->image, item.overlay ? *item.overlay : kEmpty, annotated);
            annotated_.write(annotated);
            record::toBgr8(item.frame->image, raw);
            raw_.write(raw);
            encode_ms_ +=
                std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
            ++written_;
        }
    }

    bool wait_;
    cv::VideoWriter annotated_, raw_;
    std::vector<std::filesystem::path> paths_;
    std::mutex mutex_;
    std::condition_variable wake_, room_;
    std::deque<Item> queue_;
    bool stopping_{false};
    std::uint64_t submitted_{0}, dropped_{0};
    std::atomic<std::uint64_t> written_{0};
    double encode_ms_{0.0};
    std::thread thread_;
};

// CPU time of the whole process (every thread), s: what a frame costs the machine, which a
// loaded machine's waiting does not inflate as it does wall time.
double processCpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

enum class Writer { OpenCv = 0, Mjpeg, Ffv1, H264 };

record::VideoFormat formatOf(Writer w) {
    return w == Writer::Ffv1   ? record::VideoFormat::Ffv1
           : w == Writer::H264 ? record::VideoFormat::H264
                               : record::VideoFormat::Mjpeg;
}

const char* nameOf(Writer w) {
    switch (w) {
        case Writer::OpenCv:
            return "opencv_mjpeg_avi (baseline)";
        case Writer::Mjpeg:
            return "mjpeg_mkv";
        case Writer::Ffv1:
            return "ffv1_mkv";
        case Writer::H264:
            return "h264_mp4";
    }
    return "?";
}

record::RecordingSettings recordingSettings(Writer w, record::Backpressure backpressure) {
    record::RecordingSettings s;
    s.folder = g_folder;
    s.annotated_video = true;
    s.raw_video = true;
    s.format = formatOf(w);
    s.session_name = "bench";
    s.backpressure = backpressure;
    s.encoder_threads = g_encoder_threads;
    return s;
}

void reportRecorder(benchmark::State& state, const record::RecorderStatus& st, double seconds) {
    state.counters["frames_submitted"] = double(st.frames_submitted);
    state.counters["frames_written"] = double(st.frames_written);
    state.counters["frames_dropped"] = double(st.frames_dropped);
    state.counters["ms_per_frame_slower_file"] = st.encode_ms_mean;
    state.counters["MB_per_s"] = double(st.bytes_on_disk) / (1024.0 * 1024.0) / seconds;
    for (const auto& f : st.files)
        std::filesystem::remove(f);
}

// As fast as the writer takes frames: its throughput.
void BM_Throughput(benchmark::State& state) {
    const auto w = static_cast<Writer>(state.range(0));
    state.SetLabel(nameOf(w));
    const auto frames = makeFrames(8);
    std::vector<std::shared_ptr<OverlayScene>> scenes;
    for (int i = 0; i < 8; ++i) {
        scenes.push_back(std::make_shared<OverlayScene>());
        pipeline::buildOverlayScene(makeSnapshot(i, frames[i]), {}, *scenes.back());
    }
    for (auto _ : state) {
        const auto t0 = SteadyClock::now();
        const double cpu0 = processCpu_s();
        if (w == Writer::OpenCv) {
            OpenCvBaselineRecorder rec(g_folder, /*wait=*/true);
            if (!rec.ok()) {
                state.SkipWithError("OpenCV cannot write Motion-JPEG AVI here");
                return;
            }
            for (int i = 0; i < kThroughputFrames; ++i)
                rec.submit({makeSnapshot(i, frames[i % 8]).frame, scenes[i % 8]});
            rec.stop();
            const double s = toSeconds(SteadyClock::now() - t0);
            state.counters["fps"] = rec.written() / s;
            state.counters["ms_per_frame"] = rec.msPerFrame();
            state.counters["cpu_ms_per_frame"] = (processCpu_s() - cpu0) * 1000.0 / rec.written();
            state.counters["MB_per_s"] = double(rec.bytes()) / (1024.0 * 1024.0) / s;
            rec.removeFiles();
            continue;
        }
        auto rec = record::Recorder::start(
            recordingSettings(w, record::Backpressure::WaitForRecorder), "{}");
        if (!rec) {
            state.SkipWithError(rec.error().message.c_str());
            return;
        }
        for (int i = 0; i < kThroughputFrames; ++i) {
            const auto snap = makeSnapshot(i, frames[i % 8]);
            record::RecordItem item;
            item.frame = snap.frame;
            item.telemetry = snap.telemetry;
            item.particles = snap.particles;
            item.overlay = scenes[i % 8];
            (void)(*rec)->submit(std::move(item));
        }
        (void)(*rec)->stop();
        const double s = toSeconds(SteadyClock::now() - t0);
        const auto st = (*rec)->status();
        state.counters["fps"] = st.frames_written / s;
        state.counters["ms_per_frame"] = st.encode_ms_mean;
        state.counters["cpu_ms_per_frame"] =
            (processCpu_s() - cpu0) * 1000.0 / static_cast<double>(st.frames_written);
        reportRecorder(state, st, s);
    }
}
BENCHMARK(BM_Throughput)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// One file alone (range 0: writer 1..3, range 1: 0 annotated, 1 raw): where the time goes.
void BM_OneFile(benchmark::State& state) {
    const auto w = static_cast<Writer>(state.range(0));
    const bool raw = state.range(1) == 1;
    state.SetLabel(std::string(nameOf(w)) + (raw ? " raw" : " annotated"));
    const auto frames = makeFrames(8);
    std::vector<std::shared_ptr<OverlayScene>> scenes;
    for (int i = 0; i < 8; ++i) {
        scenes.push_back(std::make_shared<OverlayScene>());
        pipeline::buildOverlayScene(makeSnapshot(i, frames[i]), {}, *scenes.back());
    }
    for (auto _ : state) {
        auto settings = recordingSettings(w, record::Backpressure::WaitForRecorder);
        settings.annotated_video = !raw;
        settings.raw_video = raw;
        const auto t0 = SteadyClock::now();
        auto rec = record::Recorder::start(settings, "{}");
        if (!rec) {
            state.SkipWithError(rec.error().message.c_str());
            return;
        }
        for (int i = 0; i < kThroughputFrames / 2; ++i) {
            record::RecordItem item;
            item.frame = makeSnapshot(i, frames[i % 8]).frame;
            item.overlay = scenes[i % 8];
            (void)(*rec)->submit(std::move(item));
        }
        (void)(*rec)->stop();
        const double s = toSeconds(SteadyClock::now() - t0);
        const auto st = (*rec)->status();
        state.counters["fps"] = st.frames_written / s;
        state.counters["ms_per_frame"] = st.encode_ms_mean;
        state.counters["KB_per_frame"] = double(st.bytes_on_disk) / 1024.0 / st.frames_written;
        reportRecorder(state, st, s);
    }
}
BENCHMARK(BM_OneFile)
    ->ArgsProduct({{1, 2, 3}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// What the GUI thread costs the machine while a session runs: the newest frame to RGBA with
// the overlay drawn, 60 times a second (the window's painting, without a screen).
class GuiLikePainter {
  public:
    explicit GuiLikePainter(pipeline::ClosedLoop& loop)
        : thread_([this, &loop] {
            record::OverlayPainterCv painter;
            cv::Mat bgr, rgba;
            OverlayScene scene;
            auto next = SteadyClock::now();
            while (!stop_) {
                next += std::chrono::microseconds(16667);
                std::this_thread::sleep_until(next);
                const auto snap = loop.latestSnapshot();
                if (!snap || !snap->frame)
                    continue;
                pipeline::buildOverlayScene(*snap, {}, scene);
                painter.render(snap->frame->image, scene, bgr);
                cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
            }
        }) {}
    ~GuiLikePainter() {
        stop_ = true;
        thread_.join();
    }

  private:
    std::atomic<bool> stop_{false};
    std::thread thread_;
};

void BM_App30fps(benchmark::State& state) {
    const auto w = static_cast<Writer>(state.range(0));
    state.SetLabel(nameOf(w));
    for (auto _ : state) {
        pipeline::PipelineSettings settings;
        settings.simulation.realtime = true;
        settings.source.play_at_frame_rate = true;
        auto devices = pipeline::openDevices(settings);
        if (!devices) {
            state.SkipWithError(devices.error().message.c_str());
            return;
        }
        const ImageToLab image_to_lab = devices.value().image_to_lab;
        pipeline::ClosedLoop loop(std::move(devices.value()), settings);
        std::unique_ptr<pipeline::SnapshotRecorder> recorder;
        std::unique_ptr<OpenCvBaselineRecorder> baseline;
        if (w == Writer::OpenCv) {
            baseline = std::make_unique<OpenCvBaselineRecorder>(g_folder, /*wait=*/false);
        } else {
            auto started = pipeline::SnapshotRecorder::start(
                recordingSettings(w, record::Backpressure::DropVideoFrames), settings);
            if (!started) {
                state.SkipWithError(started.error().message.c_str());
                return;
            }
            recorder = std::move(started.value());
        }
        pipeline::OverlayStyle style;
        loop.setFrameObserver([&](const std::shared_ptr<const pipeline::LoopSnapshot>& s) {
            if (recorder) {
                recorder->record(*s);
            } else if (s->frame) {
                auto scene = std::make_shared<OverlayScene>();
                pipeline::buildOverlayScene(*s, style, *scene);
                baseline->submit({s->frame, std::move(scene)});
            }
        });
        // Three commands into an empty queue before start: it cannot be full.
        (void)loop.post(pipeline::SelectRobotAt{PixelVec{640.0, 512.0}}).ok();
        (void)loop.post(pipeline::SetTarget{image_to_lab.toLab(ImageMicrons{150.0, 150.0})}).ok();
        (void)loop.post(pipeline::Arm{}).ok();
        const double cpu0 = processCpu_s();
        loop.start();
        {
            GuiLikePainter gui(loop);
            std::this_thread::sleep_for(std::chrono::duration<double>(g_seconds));
        }
        loop.stop();
        // Cores the whole app used (loop, simulator, GUI-like painter, recorder).
        state.counters["cores_used"] = (processCpu_s() - cpu0) / g_seconds;
        const auto last = loop.latestSnapshot();
        state.counters["loop_frames"] = last ? double(last->statistics.frames_processed) : 0.0;
        state.counters["loop_dropped"] = last ? double(last->statistics.frames_dropped) : 0.0;
        if (recorder) {
            (void)recorder->stop();
            reportRecorder(state, recorder->status(), g_seconds);
        } else {
            baseline->stop();
            state.counters["frames_submitted"] = double(baseline->submitted());
            state.counters["frames_written"] = double(baseline->written());
            state.counters["frames_dropped"] = double(baseline->dropped());
            state.counters["ms_per_frame_slower_file"] = baseline->msPerFrame();
            state.counters["MB_per_s"] = double(baseline->bytes()) / (1024.0 * 1024.0) / g_seconds;
            baseline->removeFiles();
        }
    }
}
BENCHMARK(BM_App30fps)->DenseRange(0, 3)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The overlay alone: grey -> BGR and drawing a full scene at 1280x1024.
void BM_PaintOverlay1280x1024(benchmark::State& state) {
    const auto frames = makeFrames(1);
    const auto snap = makeSnapshot(0, frames[0]);
    OverlayScene scene;
    pipeline::buildOverlayScene(snap, pipeline::OverlayStyle{}, scene);
    record::OverlayPainterCv painter;
    cv::Mat out;
    for (auto _ : state) {
        painter.render(frames[0], scene, out);
        benchmark::DoNotOptimize(out.data);
    }
}
BENCHMARK(BM_PaintOverlay1280x1024)->Unit(benchmark::kMillisecond);

// Building the scene from a snapshot (the loop thread's share).
void BM_BuildOverlayScene(benchmark::State& state) {
    const auto frames = makeFrames(1);
    const auto snap = makeSnapshot(0, frames[0]);
    OverlayScene scene;
    for (auto _ : state) {
        pipeline::buildOverlayScene(snap, pipeline::OverlayStyle{}, scene);
        benchmark::DoNotOptimize(scene.circles.data());
    }
}
BENCHMARK(BM_BuildOverlayScene)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
    // Our flags first; the rest are Google Benchmark's.
    std::vector<char*> rest{argv[0]};
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
            g_seconds = std::stod(argv[++i]);
        } else if (std::strcmp(argv[i], "--folder") == 0 && i + 1 < argc) {
            g_folder = argv[++i];
        } else if (std::strcmp(argv[i], "--encoder-threads") == 0 && i + 1 < argc) {
            g_encoder_threads = std::stoi(argv[++i]);
        } else {
            rest.push_back(argv[i]);
        }
    }
    if (g_folder.empty()) {
        g_folder = std::filesystem::temp_directory_path() / "microsteer-bench-record";
    }
    std::filesystem::create_directories(g_folder);
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
