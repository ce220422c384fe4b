#include "microsteer/record/Recorder.h"

#include <algorithm>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

#include "EventsCsv.h"
#include "FrameIntervalStatistics.h"
#include "Sidecar.h"
#include "TelemetryWriter.h"
#include "VideoFileWorker.h"

namespace microsteer::record {

namespace {

using WallClock = std::chrono::system_clock;

// Rows (telemetry of frames whose video was dropped) waiting for the recorder thread: far
// more than it ever holds unless the disk has stopped answering for minutes.
constexpr std::size_t kRowQueueCapacity = 65536;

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

Error diskFull(const std::filesystem::path& folder, std::uintmax_t available,
               std::uintmax_t needed) {
    return makeError(ErrorCategory::Fatal,
                     "disk full: " + std::to_string(available / (1024 * 1024)) + " MiB free on " +
                         folder.string() + ", recording needs at least " +
                         std::to_string(needed / (1024 * 1024)) +
                         " MiB; recording stopped (free space or choose another folder)");
}

Result<void> checkFreeSpace(const RecordingSettings& settings) {
    std::error_code ec;
    const auto space = std::filesystem::space(settings.folder, ec);
    if (ec)
        return {};  // no answer from the file system: the writes will tell
    if (space.available < settings.min_free_bytes)
        return diskFull(settings.folder, space.available, settings.min_free_bytes);
    return {};
}

// How a failure ends the recording.
enum class Failure : std::uint8_t {
    // Everything written so far is whole (low free space, a stalled encoder): the videos get
    // their index.
    Soft = 1,
    // A file refused a write: every video is cut back to the frames all of them hold.
    Hard,
};

}  // namespace

class Recorder::Impl {
  public:
    Impl(RecordingSettings settings, std::string settings_json)
        : settings_(std::move(settings))
        , has_video_(settings_.annotated_video || settings_.raw_video) {
        sidecar_.settings = settings_;
        sidecar_.settings_json = std::move(settings_json);
    }
    ~Impl() { (void)stop(); }

    Result<void> open();
    bool submit(RecordItem&& item);
    void addEvents(std::span<const DeviceEvent> events);
    RecorderStatus status() const;
    Result<void> stop();
    const std::filesystem::path& stem() const { return stem_; }

  private:
    // Recorder thread.
    void run();
    void handle(RecordItem& item, bool dispatch);
    Result<void> startVideos(const camera::Frame& frame);
    std::uint64_t videoFramesOnDisk() const;
    void commitRows(bool final);
    void writeEvents(std::vector<DeviceEvent>& events, bool failed);
    void checkWorkers();
    void closeVideos();
    void updateBytes();
    // Any thread.
    void noteFailure(const Error& error, Failure kind);
    bool waitForRoom(std::unique_lock<std::mutex>& lock);
    void fillSidecarEnd();

    const RecordingSettings settings_;
    const bool has_video_;
    SidecarContent sidecar_;
    std::optional<SidecarFile> sidecar_file_;
    std::filesystem::path stem_;

    // Recorder thread only.
    std::optional<TelemetryWriter> telemetry_;
    std::optional<EventsCsv> events_csv_;
    std::vector<std::unique_ptr<VideoFileWorker>> workers_;
    std::uint64_t next_video_index_{0};
    FrameIntervalStatistics intervals_;
    SteadyTime last_check_{};

    mutable std::mutex mutex_;
    std::condition_variable wake_;  // the recorder thread: items, progress, stop
    std::condition_variable room_;  // WaitForRecorder submitters: frames left the queue
    std::deque<RecordItem> queue_;
    std::vector<DeviceEvent> events_queue_;
    bool events_wanted_{false};  // set before the recorder thread starts, then constant
    std::uint64_t events_written_{0};
    std::uint64_t events_dropped_{0};
    bool progress_{false};
    bool recording_{false};
    bool accepting_rows_{true};
    bool stopping_{false};
    bool finished_{false};
    std::uint64_t submitted_{0};
    std::uint64_t accepted_video_{0};  // frames taken with their video
    std::uint64_t written_{0};
    std::uint64_t dropped_{0};
    std::uint64_t rows_{0};
    std::uint64_t rows_dropped_{0};
    std::uint64_t waits_{0};
    double wait_s_{0.0};
    double video_s_{0.0};
    std::uintmax_t bytes_{0};
    double encode_ms_mean_{0.0};
    std::vector<std::filesystem::path> files_;
    std::optional<Error> error_;
    std::optional<Failure> failure_;
    SteadyTime started_{SteadyClock::now()};
    std::optional<SteadyTime> stopped_at_;
    std::thread thread_;
};

Result<void> Recorder::Impl::open() {
    const auto& folder = settings_.folder;
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec || !std::filesystem::is_directory(folder)) {
        return makeError(ErrorCategory::InvalidArgument,
                         "cannot create the recording folder " + folder.string() + ": " +
                             (ec ? ec.message() : std::string("not a directory")) +
                             " (choose a writable folder)");
    }
    if (auto r = checkFreeSpace(settings_); !r)
        return r;
    if (has_video_) {
        if (auto r = VideoFileWriter::checkEncoder(settings_.format); !r)
            return r;
    }
    sidecar_.start_time = WallClock::now();
    started_ = SteadyClock::now();
    std::string name = settings_.session_name;
    if (name.empty()) {
        // Two recordings in the same second get -2, -3: never overwrite a recording.
        const std::string base = defaultSessionName(sidecar_.start_time);
        name = base;
        for (int i = 2; std::filesystem::exists(folder / (name + ".json")); ++i)
            name = base + "-" + std::to_string(i);
    }
    stem_ = folder / name;
    auto telemetry = TelemetryWriter::create(stem_, settings_.telemetry_csv, settings_.tracks_csv);
    if (!telemetry)
        return telemetry.error();
    telemetry_.emplace(std::move(telemetry.value()));
    files_.push_back(withSuffix(stem_, ".json"));
    for (const auto& f : telemetry_->files())
        files_.push_back(f);
    if (settings_.telemetry_csv) {
        auto events = EventsCsv::create(stem_, started_);
        if (!events)
            return events.error();
        events_csv_.emplace(std::move(events.value()));
        events_wanted_ = true;
        files_.push_back(events_csv_->path());
    }
    sidecar_.files = files_;
    auto sidecar = SidecarFile::create(withSuffix(stem_, ".json"), sidecar_);
    if (!sidecar)
        return sidecar.error();
    sidecar_file_.emplace(std::move(sidecar.value()));
    recording_ = true;
    last_check_ = SteadyClock::now();
    thread_ = std::thread([this] { run(); });
    return {};
}

// WaitForRecorder: until the encoders have room, the recording ends, or max_wait passes.
bool Recorder::Impl::waitForRoom(std::unique_lock<std::mutex>& lock) {
    auto has_room = [&] {
        return !recording_ || stopping_ ||
               accepted_video_ - written_ <
                   std::max<std::size_t>(1, settings_.lossless_queue_capacity);
    };
    if (has_room())
        return recording_ && !stopping_;  // no wait: taken unless the recording ended
    const auto t0 = SteadyClock::now();
    const bool room = room_.wait_for(lock, settings_.max_wait, has_room);
    ++waits_;
    wait_s_ += toSeconds(SteadyClock::now() - t0);
    if (!room) {
        lock.unlock();
        noteFailure(makeError(ErrorCategory::Timeout,
                              "the video encoders took no frame for " +
                                  std::to_string(settings_.max_wait.count()) +
                                  " ms (the disk or an encoder stalled); recording stopped"),
                    Failure::Soft);
        lock.lock();
        return false;
    }
    return recording_ && !stopping_;
}

bool Recorder::Impl::submit(RecordItem&& item) {
    bool video_taken = false;
    {
        std::unique_lock lock(mutex_);
        if (!recording_ || stopping_)
            return false;
        const bool has_frame = item.frame && !item.frame->image.empty();
        if (has_video_ && has_frame) {
            video_taken = settings_.backpressure == Backpressure::WaitForRecorder
                              ? waitForRoom(lock)
                              : accepted_video_ - written_ < settings_.queue_capacity;
        }
        // The recording may have ended while this waited: the row still counts as long as
        // the recorder thread takes rows.
        if (!accepting_rows_)
            return false;
        ++submitted_;
        if (!video_taken) {
            if (has_video_ && has_frame)
                ++dropped_;
            item.frame.reset();  // the row goes on without the frame
            item.overlay.reset();
        }
        if (queue_.size() >= kRowQueueCapacity) {
            ++rows_dropped_;
            return false;
        }
        if (video_taken)
            ++accepted_video_;
        queue_.push_back(std::move(item));
    }
    wake_.notify_one();
    return video_taken || !has_video_;
}

void Recorder::Impl::addEvents(std::span<const DeviceEvent> events) {
    if (events.empty())
        return;
    {
        std::lock_guard lock(mutex_);
        if (!events_wanted_ || !accepting_rows_ || error_ ||
            events_queue_.size() + events.size() > kRowQueueCapacity) {
            events_dropped_ += events.size();
            return;
        }
        events_queue_.insert(events_queue_.end(), events.begin(), events.end());
        progress_ = true;
    }
    wake_.notify_one();
}

// On the recorder thread: the events handed over since the last batch, committed at once
// (a few rows a minute: no reason to hold them). A refused write stops the recording as a
// refused telemetry row does.
void Recorder::Impl::writeEvents(std::vector<DeviceEvent>& events, bool failed) {
    if (!events_csv_ || events.empty())
        return;
    if (failed) {
        std::lock_guard lock(mutex_);
        events_dropped_ += events.size();
        events.clear();
        return;
    }
    events_csv_->add(events);
    const Result<void> committed = events_csv_->commit();
    {
        std::lock_guard lock(mutex_);
        events_written_ = events_csv_->rowsWritten();
        if (!committed)
            events_dropped_ += events.size();
    }
    events.clear();
    if (!committed)
        noteFailure(committed.error(), Failure::Hard);
}

RecorderStatus Recorder::Impl::status() const {
    std::lock_guard lock(mutex_);
    RecorderStatus s;
    s.recording = recording_ && !stopping_;
    s.frames_submitted = submitted_;
    s.frames_written = written_;
    s.frames_dropped = dropped_;
    s.telemetry_rows = rows_;
    s.rows_dropped = rows_dropped_;
    s.events_written = events_written_;
    s.events_dropped = events_dropped_;
    s.video_s = video_s_;
    s.waits = waits_;
    s.wait_s_total = wait_s_;
    s.bytes_on_disk = bytes_;
    s.elapsed =
        std::chrono::duration<double>((stopped_at_ ? *stopped_at_ : SteadyClock::now()) - started_);
    s.files = files_;
    s.last_error = error_;
    s.encode_ms_mean = encode_ms_mean_;
    return s;
}

void Recorder::Impl::noteFailure(const Error& error, Failure kind) {
    {
        std::lock_guard lock(mutex_);
        if (!error_)
            error_ = error;
        if (!failure_ || kind == Failure::Hard)
            failure_ = kind;
        recording_ = false;
    }
    wake_.notify_all();
    room_.notify_all();
}

void Recorder::Impl::run() {
    while (true) {
        std::deque<RecordItem> batch;
        std::vector<DeviceEvent> events;
        bool ending = false;
        bool failed = false;
        {
            std::unique_lock lock(mutex_);
            wake_.wait_for(lock, settings_.free_space_check_interval, [&] {
                return !queue_.empty() || progress_ || stopping_ || error_.has_value();
            });
            progress_ = false;
            batch.swap(queue_);
            events.swap(events_queue_);
            ending = stopping_ || error_.has_value();
            failed = error_.has_value();
        }
        for (RecordItem& item : batch)
            handle(item, /*dispatch=*/!failed);
        writeEvents(events, failed);
        if (!failed) {
            checkWorkers();
            commitRows(/*final=*/false);
        }
        if (SteadyClock::now() - last_check_ >= settings_.free_space_check_interval) {
            last_check_ = SteadyClock::now();
            if (auto r = checkFreeSpace(settings_); !r && !failed)
                noteFailure(r.error(), Failure::Soft);
            updateBytes();
        }
        if (ending) {
            std::lock_guard lock(mutex_);
            if (queue_.empty() && events_queue_.empty()) {
                accepting_rows_ = false;  // every row submitted so far is in the CSV now
                break;
            }
        }
    }
    closeVideos();
    commitRows(/*final=*/true);
    if (auto r = telemetry_->close(); !r)
        noteFailure(r.error(), Failure::Hard);
    if (events_csv_) {
        if (auto r = events_csv_->close(); !r)
            noteFailure(r.error(), Failure::Hard);
    }
    updateBytes();
}

// One camera frame: its video to the encoders (when it was taken and the recording goes
// on), its row to the telemetry.
void Recorder::Impl::handle(RecordItem& item, bool dispatch) {
    std::optional<std::uint64_t> video_index;
    if (item.simulation)
        sidecar_.simulation = true;  // before the videos start: their sidecar says so
    if (item.frame) {
        if (dispatch && workers_.empty()) {
            if (auto r = startVideos(*item.frame); !r) {
                noteFailure(r.error(), Failure::Hard);
                dispatch = false;
            }
        }
        if (dispatch) {
            video_index = next_video_index_++;
            const double time_s =
                item.frame->source_time_s - sidecar_.first_frame_source_time_s.value_or(0.0);
            for (auto& w : workers_)
                w->push({item.frame, item.overlay, time_s});
        }
    }
    intervals_.add(item.telemetry.t_s);
    telemetry_->add(item.telemetry, std::move(item.particles), video_index, item.simulation);
}

Result<void> Recorder::Impl::startVideos(const camera::Frame& frame) {
    const cv::Mat& image = frame.image;
    sidecar_.width_px = image.cols;
    sidecar_.height_px = image.rows;
    sidecar_.raw_channels = image.channels() == 1 ? 1 : 3;
    // Only FFV1 keeps 16 bits; the other codecs store 8.
    sidecar_.raw_bits =
        image.depth() == CV_16U && image.channels() == 1 && settings_.format == VideoFormat::Ffv1
            ? 16
            : 8;
    sidecar_.first_frame_source_time_s = frame.source_time_s;
    VideoFileSpec spec;
    spec.format = settings_.format;
    spec.nominal_fps = settings_.container_fps > 0.0 ? settings_.container_fps : 30.0;
    spec.mjpeg_quality = settings_.mjpeg_quality;
    spec.h264_crf = settings_.h264_crf;
    spec.h264_preset = settings_.h264_preset;
    spec.encoder_threads = settings_.encoder_threads;
    const std::string ext(fileExtension(settings_.format));
    auto progress = [this] {
        {
            std::lock_guard lock(mutex_);
            progress_ = true;
        }
        wake_.notify_one();
    };
    auto add = [&](VideoFileWorker::Role role, const char* suffix) {
        const auto path = withSuffix(stem_, suffix + ext);
        workers_.push_back(std::make_unique<VideoFileWorker>(
            role, path, spec, settings_.overlay_visibility, progress));
        std::lock_guard lock(mutex_);
        files_.push_back(path);
    };
    if (settings_.annotated_video)
        add(VideoFileWorker::Role::Annotated, "-annotated");
    if (settings_.raw_video)
        add(VideoFileWorker::Role::Raw, "-raw");
    {
        std::lock_guard lock(mutex_);
        sidecar_.files = files_;
    }
    return sidecar_file_->rewrite(sidecar_);
}

std::uint64_t Recorder::Impl::videoFramesOnDisk() const {
    if (workers_.empty())
        return 0;
    std::uint64_t n = std::numeric_limits<std::uint64_t>::max();
    for (const auto& w : workers_)
        n = std::min(n, w->framesOnDisk());
    return n;
}

// Rows whose frames are on disk go to the CSVs; waiting submitters learn there is room.
void Recorder::Impl::commitRows(bool final) {
    const std::uint64_t on_disk = videoFramesOnDisk();
    double video_s = std::numeric_limits<double>::max();
    for (const auto& w : workers_)
        video_s = std::min(video_s, w->lastTime_s());
    const Result<void> committed = telemetry_->commit(on_disk, final);
    {
        std::lock_guard lock(mutex_);
        written_ = on_disk;
        video_s_ = workers_.empty() ? 0.0 : video_s;
        rows_ = telemetry_->rowsWritten();
    }
    room_.notify_all();
    if (!committed)
        noteFailure(committed.error(), Failure::Hard);
}

void Recorder::Impl::checkWorkers() {
    for (const auto& w : workers_) {
        if (auto e = w->error())
            noteFailure(*e, Failure::Hard);
    }
}

// After the last item: every video ends with the same frames, with its index when nothing
// failed, cut back to the frames all of them hold when a file refused a write.
void Recorder::Impl::closeVideos() {
    bool soft_stop = true;
    {
        std::lock_guard lock(mutex_);
        soft_stop = failure_ != Failure::Hard;
    }
    for (auto& w : workers_) {
        if (soft_stop)
            w->drain();
        else
            w->halt();
    }
    checkWorkers();
    {
        std::lock_guard lock(mutex_);
        soft_stop = failure_ != Failure::Hard;
    }
    const std::uint64_t common = videoFramesOnDisk();
    for (auto& w : workers_) {
        const Result<void> closed = soft_stop ? w->close() : w->abandon(common);
        if (!closed)
            noteFailure(closed.error(), Failure::Hard);
    }
    double slowest_ms = 0.0;
    sidecar_.videos.clear();
    for (const auto& w : workers_) {
        sidecar_.videos.push_back(w->describe());
        slowest_ms = std::max(slowest_ms, sidecar_.videos.back().encode_ms_mean);
    }
    std::lock_guard lock(mutex_);
    encode_ms_mean_ = slowest_ms;
}

void Recorder::Impl::updateBytes() {
    std::vector<std::filesystem::path> files;
    {
        std::lock_guard lock(mutex_);
        files = files_;
    }
    std::uintmax_t total = 0;
    std::error_code ec;
    for (const auto& f : files) {
        const auto n = std::filesystem::file_size(f, ec);
        if (!ec)
            total += n;
    }
    std::lock_guard lock(mutex_);
    bytes_ = total;
}

void Recorder::Impl::fillSidecarEnd() {
    sidecar_.end_time = WallClock::now();
    sidecar_.files = files_;
    sidecar_.frames_submitted = submitted_;
    sidecar_.frames_written = written_;
    sidecar_.frames_dropped = dropped_;
    sidecar_.telemetry_rows = rows_;
    sidecar_.rows_dropped = rows_dropped_;
    sidecar_.events_written = events_written_;
    sidecar_.waits = waits_;
    sidecar_.wait_s_total = wait_s_;
    sidecar_.source_rate = intervals_.get();
    sidecar_.encode_ms_mean = encode_ms_mean_;
    if (error_)
        sidecar_.error = error_->message;
}

Result<void> Recorder::Impl::stop() {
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
    wake_.notify_all();
    room_.notify_all();
    thread_.join();
    std::lock_guard lock(mutex_);
    // Every frame taken is now written or known not to be: the counts add up.
    if (has_video_)
        dropped_ = submitted_ - written_;
    fillSidecarEnd();
    if (auto r = sidecar_file_->rewrite(sidecar_); !r && !error_)
        error_ = r.error();
    recording_ = false;
    finished_ = true;
    stopped_at_ = SteadyClock::now();
    return error_ ? Result<void>(*error_) : Result<void>();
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
void Recorder::addEvents(std::span<const DeviceEvent> events) {
    impl_->addEvents(events);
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
