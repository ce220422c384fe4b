#include "microsteer/record/Recorder.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "CsvFile.h"
#include "Sidecar.h"
#include "VideoFileWriter.h"
#include "microsteer/record/OverlayPainterCv.h"
#include "microsteer/record/TelemetryCsv.h"

namespace microsteer::record {

namespace {

using WallClock = std::chrono::system_clock;

std::string defaultSessionName(WallClock::time_point t) {
    const std::time_t tt = WallClock::to_time_t(t);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char buf[40];
    std::strftime(buf, sizeof buf, "microsteer-%Y%m%d-%H%M%S", &tm);
    return buf;
}

std::filesystem::path withSuffix(const std::filesystem::path& stem, const std::string& suffix) {
    std::filesystem::path p = stem;
    p += suffix;
    return p;
}

// Welford's running mean and variance of the frame interval.
class IntervalStatistics {
  public:
    void add(double interval_ms) {
        ++n_;
        const double d = interval_ms - mean_;
        mean_ += d / static_cast<double>(n_);
        m2_ += d * (interval_ms - mean_);
        min_ = n_ == 1 ? interval_ms : std::min(min_, interval_ms);
        max_ = n_ == 1 ? interval_ms : std::max(max_, interval_ms);
    }
    FrameRateStatistics get() const {
        FrameRateStatistics s;
        s.intervals = n_;
        s.mean_interval_ms = mean_;
        s.min_interval_ms = min_;
        s.max_interval_ms = max_;
        s.stddev_interval_ms = n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0.0;
        return s;
    }

  private:
    std::uint64_t n_{0};
    double mean_{0.0};
    double m2_{0.0};
    double min_{0.0};
    double max_{0.0};
};

Error diskFull(const std::filesystem::path& folder, std::uintmax_t available,
               std::uintmax_t needed) {
    return makeError(ErrorCategory::Fatal,
                     "disk full: " + std::to_string(available / (1024 * 1024)) + " MiB free on " +
                         folder.string() + ", recording needs at least " +
                         std::to_string(needed / (1024 * 1024)) +
                         " MiB; recording stopped (free space or choose another folder)");
}

}  // namespace

class Recorder::Impl {
  public:
    Impl(RecordingSettings settings, std::string settings_json)
        : settings_(std::move(settings)), painter_(settings_.overlay_visibility) {
        sidecar_.settings = settings_;
        sidecar_.settings_json = std::move(settings_json);
    }

    ~Impl() { (void)stop(); }

    Result<void> open() {
        const auto& folder = settings_.folder;
        std::error_code ec;
        std::filesystem::create_directories(folder, ec);
        if (ec || !std::filesystem::is_directory(folder)) {
            return makeError(ErrorCategory::InvalidArgument,
                             "cannot create the recording folder " + folder.string() + ": " +
                                 (ec ? ec.message() : std::string("not a directory")) +
                                 " (choose a writable folder)");
        }
        if (auto r = checkFreeSpace(); !r)
            return r;
        if (settings_.annotated_video || settings_.raw_video) {
            if (auto r = VideoFileWriter::checkEncoder(settings_.format, folder); !r)
                return r;
        }
        sidecar_.start_time = WallClock::now();
        started_ = SteadyClock::now();
        std::string name = settings_.session_name;
        if (name.empty()) {
            // Two recordings in the same second get -2, -3: never overwrite a recording.
            const std::string base = defaultSessionName(sidecar_.start_time);
            name = base;
            for (int i = 2; std::filesystem::exists(folder / (name + ".json")); ++i) {
                name = base + "-" + std::to_string(i);
            }
        }
        stem_ = folder / name;
        sidecar_path_ = withSuffix(stem_, ".json");
        files_.push_back(sidecar_path_);
        const std::string ext(fileExtension(settings_.format));
        if (settings_.annotated_video)
            annotated_path_ = withSuffix(stem_, "-annotated" + ext);
        if (settings_.raw_video)
            raw_path_ = withSuffix(stem_, "-raw" + ext);
        if (settings_.telemetry_csv) {
            auto f = CsvFile::create(withSuffix(stem_, "-telemetry.csv"));
            if (!f)
                return f.error();
            telemetry_.emplace(std::move(f.value()));
            files_.push_back(telemetry_->path());
        }
        if (settings_.tracks_csv) {
            auto f = CsvFile::create(withSuffix(stem_, "-tracks.csv"));
            if (!f)
                return f.error();
            tracks_.emplace(std::move(f.value()));
            files_.push_back(tracks_->path());
            if (auto r = tracks_->write(tracksCsvHeader()); !r)
                return r;
            if (auto r = tracks_->flush(); !r)
                return r;
        }
        sidecar_.files = files_;
        if (auto r = writeSidecar(sidecar_path_, sidecar_); !r)
            return r;
        recording_ = true;
        thread_ = std::thread([this] { run(); });
        return {};
    }

    bool submit(RecordItem&& item) {
        {
            std::lock_guard lock(mutex_);
            ++submitted_;
            if (!recording_ || stopping_)
                return false;
            if (queue_.size() >= settings_.queue_capacity) {
                ++dropped_;
                return false;
            }
            queue_.push_back(std::move(item));
        }
        wake_.notify_one();
        return true;
    }

    RecorderStatus status() const {
        std::lock_guard lock(mutex_);
        RecorderStatus s;
        s.recording = recording_ && !stopping_;
        s.frames_submitted = submitted_;
        s.frames_written = written_;
        s.frames_dropped = dropped_;
        s.bytes_on_disk = bytes_;
        s.elapsed = std::chrono::duration<double>(
            (stopped_at_ ? *stopped_at_ : SteadyClock::now()) - started_);
        s.files = files_;
        s.last_error = error_;
        s.encode_ms_mean = encode_ms_mean_;
        return s;
    }

    Result<void> stop() {
        {
            std::lock_guard lock(mutex_);
            if (finished_)
                return error_ ? Result<void>(*error_) : Result<void>();
            stopping_ = true;
            if (!thread_.joinable()) {
                // start() failed before the thread ran: nothing was recorded.
                finished_ = true;
                recording_ = false;
                return error_ ? Result<void>(*error_) : Result<void>();
            }
        }
        wake_.notify_one();
        thread_.join();
        annotated_.reset();
        raw_.reset();
        if (telemetry_)
            noteFailure(telemetry_->close());
        if (tracks_)
            noteFailure(tracks_->close());
        updateBytes();
        std::lock_guard lock(mutex_);
        sidecar_.end_time = WallClock::now();
        sidecar_.files = files_;
        sidecar_.frames_submitted = submitted_;
        sidecar_.frames_written = written_;
        sidecar_.frames_dropped = dropped_;
        sidecar_.source_rate = intervals_.get();
        sidecar_.encode_ms_mean = encode_ms_mean_;
        if (error_)
            sidecar_.error = error_->message;
        if (!sidecar_path_.empty()) {
            auto r = writeSidecar(sidecar_path_, sidecar_);
            if (!r && !error_)
                error_ = r.error();
        }
        recording_ = false;
        finished_ = true;
        stopped_at_ = SteadyClock::now();
        return error_ ? Result<void>(*error_) : Result<void>();
    }

    const std::filesystem::path& stem() const { return stem_; }

  private:
    void run() {
        auto last_flush = SteadyClock::now();
        while (true) {
            std::optional<RecordItem> item;
            {
                std::unique_lock lock(mutex_);
                wake_.wait_for(lock, settings_.flush_interval / 2,
                               [&] { return stopping_ || !queue_.empty(); });
                if (!queue_.empty()) {
                    item.emplace(std::move(queue_.front()));
                    queue_.pop_front();
                } else if (stopping_) {
                    break;
                }
            }
            if (item && !failed())
                write(*item);
            const auto now = SteadyClock::now();
            if (now - last_flush >= settings_.flush_interval && !failed()) {
                last_flush = now;
                flushAndCheck();
            }
        }
        if (!failed())
            flushAndCheck();
    }

    bool failed() const {
        std::lock_guard lock(mutex_);
        return error_.has_value();
    }

    void noteFailure(const Result<void>& r) {
        if (r)
            return;
        std::lock_guard lock(mutex_);
        if (!error_)
            error_ = r.error();
        recording_ = false;
        // What is queued can no longer be written: count it as dropped.
        dropped_ += queue_.size();
        queue_.clear();
    }

    Result<void> checkFreeSpace() {
        std::error_code ec;
        const auto space = std::filesystem::space(settings_.folder, ec);
        if (ec)
            return {};  // no answer from the file system: the writes will tell
        if (space.available < settings_.min_free_bytes) {
            return diskFull(settings_.folder, space.available, settings_.min_free_bytes);
        }
        return {};
    }

    void updateBytes() {
        std::uintmax_t total = 0;
        std::error_code ec;
        for (const auto& f : files_) {
            const auto n = std::filesystem::file_size(f, ec);
            if (!ec)
                total += n;
        }
        std::lock_guard lock(mutex_);
        bytes_ = total;
    }

    void flushAndCheck() {
        if (telemetry_)
            noteFailure(telemetry_->flush());
        if (tracks_)
            noteFailure(tracks_->flush());
        noteFailure(checkFreeSpace());
        updateBytes();
    }

    Result<void> openVideos(const cv::Mat& image) {
        const cv::Size size = image.size();
        sidecar_.width_px = size.width;
        sidecar_.height_px = size.height;
        sidecar_.raw_channels = image.channels() == 1 ? 1 : 3;
        if (annotated_path_) {
            auto w =
                VideoFileWriter::open(*annotated_path_, settings_.format, settings_.container_fps,
                                      size, true, settings_.mjpeg_quality);
            if (!w)
                return w.error();
            annotated_.emplace(std::move(w.value()));
            addFile(*annotated_path_);
        }
        if (raw_path_) {
            // OpenCV 4.6's Motion-JPEG encoder fails on grey frames (an assertion in put_bits):
            // they are written as BGR with equal channels, and replay turns them grey again.
            const bool colour = image.channels() != 1 || settings_.format == VideoFormat::MjpegAvi;
            auto w = VideoFileWriter::open(*raw_path_, settings_.format, settings_.container_fps,
                                           size, colour, settings_.mjpeg_quality);
            if (!w)
                return w.error();
            raw_.emplace(std::move(w.value()));
            addFile(*raw_path_);
        }
        if (telemetry_) {
            if (auto r = telemetry_->write(telemetryCsvHeader(sidecar_.simulation)); !r)
                return r;
        }
        return writeSidecar(sidecar_path_, sidecar_);
    }

    void addFile(const std::filesystem::path& p) {
        std::lock_guard lock(mutex_);
        files_.push_back(p);
        sidecar_.files = files_;
    }

    void write(const RecordItem& item) {
        if (!item.frame || item.frame->image.empty())
            return;
        const cv::Mat& image = item.frame->image;
        const auto t0 = SteadyClock::now();
        if (written_local_ == 0) {
            sidecar_.simulation = item.simulation;
            if (auto r = openVideos(image); !r) {
                noteFailure(r);
                return;
            }
        } else if (image.size() != cv::Size(sidecar_.width_px, sidecar_.height_px)) {
            noteFailure(makeError(ErrorCategory::InvalidArgument,
                                  "the frame size changed during the recording to " +
                                      std::to_string(image.cols) + "x" +
                                      std::to_string(image.rows) + "; recording " + stem_.string() +
                                      " stopped (start a new one)"));
            return;
        }
        if (annotated_) {
            static const OverlayScene kEmpty{};
            painter_.render(image, item.overlay ? *item.overlay : kEmpty, annotated_bgr_);
            annotated_->write(annotated_bgr_);
        }
        if (raw_) {
            const bool as_is = image.depth() == CV_8U &&
                               (raw_->colour() ? image.channels() == 3 : image.channels() == 1);
            if (as_is) {
                raw_->write(image);
            } else if (raw_->colour()) {
                toBgr8(image, raw_scratch_);
                raw_->write(raw_scratch_);
            } else {
                image.convertTo(raw_scratch_, CV_8U, 1.0 / 256.0);
                raw_->write(raw_scratch_);
            }
        }
        if (telemetry_) {
            line_.clear();
            appendTelemetryCsvRow(item.telemetry, written_local_, sidecar_.simulation, line_);
            if (auto r = telemetry_->write(line_); !r) {
                noteFailure(r);
                return;
            }
        }
        if (tracks_ && !item.particles.empty()) {
            line_.clear();
            appendTracks(item.particles, line_);
            if (auto r = tracks_->write(line_); !r) {
                noteFailure(r);
                return;
            }
        }
        if (written_local_ > 0) {
            intervals_.add((item.frame->source_time_s - last_source_time_s_) * 1000.0);
        }
        last_source_time_s_ = item.frame->source_time_s;
        ++written_local_;
        const double ms =
            std::chrono::duration<double, std::milli>(SteadyClock::now() - t0).count();
        std::lock_guard lock(mutex_);
        written_ = written_local_;
        encode_ms_mean_ += (ms - encode_ms_mean_) / static_cast<double>(written_local_);
    }

    static void appendTracks(const std::vector<ParticleRecord>& particles, std::string& line);

    RecordingSettings settings_;
    OverlayPainterCv painter_;
    SidecarContent sidecar_;
    std::filesystem::path stem_;
    std::filesystem::path sidecar_path_;
    std::optional<std::filesystem::path> annotated_path_;
    std::optional<std::filesystem::path> raw_path_;
    std::optional<CsvFile> telemetry_;
    std::optional<CsvFile> tracks_;
    std::optional<VideoFileWriter> annotated_;
    std::optional<VideoFileWriter> raw_;

    // Recorder thread only.
    cv::Mat annotated_bgr_;
    cv::Mat raw_scratch_;
    std::string line_;
    std::uint64_t written_local_{0};
    double last_source_time_s_{0.0};
    IntervalStatistics intervals_;

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<RecordItem> queue_;
    bool recording_{false};
    bool stopping_{false};
    bool finished_{false};
    std::uint64_t submitted_{0};
    std::uint64_t written_{0};
    std::uint64_t dropped_{0};
    std::uintmax_t bytes_{0};
    double encode_ms_mean_{0.0};
    std::vector<std::filesystem::path> files_;
    std::optional<Error> error_;
    SteadyTime started_{SteadyClock::now()};
    std::optional<SteadyTime> stopped_at_;
    std::thread thread_;
};

void Recorder::Impl::appendTracks(const std::vector<ParticleRecord>& particles, std::string& line) {
    char buf[32];
    auto num = [&](double v) {
        const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
        line.append(buf, r.ptr);
    };
    for (const ParticleRecord& p : particles) {
        auto r = std::to_chars(buf, buf + sizeof buf, p.frame);
        line.append(buf, r.ptr);
        line.push_back(',');
        r = std::to_chars(buf, buf + sizeof buf, p.particle);
        line.append(buf, r.ptr);
        line.push_back(',');
        num(p.x_px);
        line.push_back(',');
        num(p.y_px);
        line.push_back(',');
        num(p.mass);
        line.push_back(',');
        num(p.size_px);
        line.push_back(',');
        num(p.ecc);
        line.push_back('\n');
    }
}

Result<std::unique_ptr<Recorder>> Recorder::start(const RecordingSettings& settings,
                                                  std::string settings_json) {
    auto impl = std::make_unique<Impl>(settings, std::move(settings_json));
    if (auto r = impl->open(); !r)
        return r.error();
    return std::make_unique<Recorder>(std::move(impl));
}

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;
bool Recorder::submit(RecordItem item) {
    return impl_->submit(std::move(item));
}
RecorderStatus Recorder::status() const {
    return impl_->status();
}
Result<void> Recorder::stop() {
    return impl_->stop();
}
const std::filesystem::path& Recorder::stem() const {
    return impl_->stem();
}

}  // namespace microsteer::record
