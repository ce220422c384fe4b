#include "microsteer/record/ReplaySource.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <utility>

#include "microsteer/record/CsvTable.h"
#include "microsteer/record/VideoFileReader.h"

namespace microsteer::record {

namespace {

// Today's containers first, then the AVI of recordings made before them.
constexpr const char* kRawVideos[] = {"-raw.mkv", "-raw.mp4", "-raw.avi"};

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// <stem>-raw.mkv, <stem>.json or <stem> -> <stem>
std::filesystem::path stemOf(const std::filesystem::path& path) {
    const std::string s = path.string();
    for (const char* ext : kRawVideos) {
        if (endsWith(s, ext))
            return s.substr(0, s.size() - std::string(ext).size());
    }
    if (endsWith(s, ".json"))
        return s.substr(0, s.size() - 5);
    return path;
}

std::filesystem::path withSuffix(const std::filesystem::path& stem, const char* suffix) {
    std::filesystem::path p = stem;
    p += suffix;
    return p;
}

// The camera gave grey frames (the sidecar's raw_channels).
bool sidecarSaysGrey(const std::filesystem::path& stem) {
    std::ifstream in(withSuffix(stem, ".json"));
    if (!in)
        return false;
    const auto j = nlohmann::json::parse(in, nullptr, false);
    return !j.is_discarded() && j.contains("video") && j["video"].value("raw_channels", 3) == 1;
}

// The rows of the frames in the video, in order: every row of a recording made before the
// video_written column existed (one row per video frame then), else the rows that say 1.
std::vector<ReplaySource::Timing> videoTiming(const std::filesystem::path& stem) {
    std::vector<ReplaySource::Timing> timing;
    auto csv = CsvTable::read(withSuffix(stem, "-telemetry.csv"));
    if (!csv)
        return timing;
    const auto frame = csv->column("frame");
    const auto t = csv->column("t_s");
    const auto written = csv->column("video_written");
    if (!frame || !t)
        return timing;
    timing.reserve(csv->rows());
    for (std::size_t r = 0; r < csv->rows(); ++r) {
        if (written && csv->number(r, *written) != 1.0)
            continue;
        timing.push_back({static_cast<std::uint64_t>(csv->number(r, *frame)), csv->number(r, *t)});
    }
    return timing;
}

}  // namespace

Result<std::unique_ptr<ReplaySource>> ReplaySource::open(const std::filesystem::path& path) {
    const auto stem = stemOf(path);
    std::filesystem::path video;
    for (const char* ext : kRawVideos) {
        if (video.empty() && std::filesystem::exists(withSuffix(stem, ext)))
            video = withSuffix(stem, ext);
    }
    if (video.empty()) {
        return makeError(
            ErrorCategory::InvalidArgument,
            "replay: no raw video " + stem.string() +
                "-raw.mkv/.mp4/.avi (record with the raw video on to replay a session)");
    }
    auto reader = VideoFileReader::open(video);
    if (!reader) {
        return makeError(ErrorCategory::Fatal, "replay: " + reader.error().message +
                                                   " (damaged, or a format this FFmpeg cannot "
                                                   "read)");
    }
    // Grey Motion-JPEG frames are stored as luma with neutral chroma: hand back the luma.
    if (!reader.value()->storesGrey() && sidecarSaysGrey(stem)) {
        reader = VideoFileReader::open(video, ReadPixels::Grey8);
        if (!reader)
            return makeError(ErrorCategory::Fatal, "replay: " + reader.error().message);
    }
    const double fps = reader.value()->nominalFps().value_or(30.0);
    std::vector<Timing> timing = videoTiming(stem);
    const std::size_t frame_count =
        !timing.empty() ? timing.size()
                        : static_cast<std::size_t>(reader.value()->frameCountHint());
    return std::make_unique<ReplaySource>(std::move(reader.value()), video, std::move(timing), fps,
                                          frame_count);
}

ReplaySource::ReplaySource(std::unique_ptr<VideoFileReader> reader, std::filesystem::path video,
                           std::vector<Timing> timing, double fps, std::size_t frame_count)
    : reader_(std::move(reader))
    , video_(std::move(video))
    , timing_(std::move(timing))
    , fps_(fps)
    , frame_count_(frame_count) {}

ReplaySource::~ReplaySource() = default;

// From the telemetry; past its end (a crash cut the CSV shorter than the video), from the
// container's presentation times.
ReplaySource::Timing ReplaySource::timingOf(std::size_t index, double pts_s) {
    if (index < timing_.size()) {
        last_row_pts_s_ = pts_s;
        return timing_[index];
    }
    if (timing_.empty())
        return {index, pts_s};
    const std::size_t extra = index - timing_.size() + 1;
    const double since_last_row_s =
        last_row_pts_s_ ? pts_s - *last_row_pts_s_ : static_cast<double>(extra) / fps_;
    return {timing_.back().sequence + extra, timing_.back().t_s + since_last_row_s};
}

Result<camera::FramePtr> ReplaySource::grab(std::chrono::milliseconds /*timeout*/) {
    Result<VideoFrame> decoded = reader_->read();
    if (!decoded) {
        if (decoded.error().category == ErrorCategory::EndOfStream)
            return makeError(ErrorCategory::EndOfStream,
                             "replay of " + video_.string() + " finished");
        return decoded.error();
    }
    const Timing timing = timingOf(next_, decoded->pts_s);
    ++next_;
    auto frame = std::make_shared<camera::Frame>();
    frame->image = std::move(decoded->image);
    frame->sequence = timing.sequence;
    frame->source_time_s = timing.t_s;
    frame->capture_time = SteadyClock::now();
    frame->arrival_time = frame->capture_time;
    return camera::FramePtr(std::move(frame));
}

std::string ReplaySource::describe() const {
    return "replay of " + video_.filename().string() + " (" + std::to_string(frame_count_) +
           " frames, " + std::to_string(static_cast<int>(fps_ + 0.5)) + " fps)";
}

std::optional<double> ReplaySource::nominalFps() const {
    return fps_;
}

Result<std::unique_ptr<camera::FrameSource>> openReplaySource(const std::filesystem::path& path) {
    auto r = ReplaySource::open(path);
    if (!r)
        return r.error();
    return std::unique_ptr<camera::FrameSource>(std::move(r.value()));
}

}  // namespace microsteer::record
