#include "Sidecar.h"

#include <fcntl.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <string_view>

#include "microsteer/core/Version.h"

namespace microsteer::record {

namespace {

// Room kept on disk for the final sidecar: ten times a typical one (settings included).
constexpr off_t kReservedBytes = 64 * 1024;

nlohmann::json parsedOrText(const std::string& text) {
    if (text.empty())
        return nullptr;
    auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded())
        return text;  // keep what we were given rather than lose it
    return j;
}

nlohmann::json recordingJson(const RecordingSettings& s) {
    return {
        {"folder", s.folder.string()},
        {"format", std::string(toString(s.format))},
        {"annotated_video", s.annotated_video},
        {"raw_video", s.raw_video},
        {"container_fps", s.container_fps},
        {"mjpeg_quality", s.mjpeg_quality},
        {"h264_crf", s.h264_crf},
        {"h264_preset", s.h264_preset},
        {"encoder_threads", s.encoder_threads},
        {"telemetry_csv", s.telemetry_csv},
        {"tracks_csv", s.tracks_csv},
        {"backpressure", std::string(toString(s.backpressure))},
        {"queue_capacity", s.queue_capacity},
        {"lossless_queue_capacity", s.lossless_queue_capacity},
        {"max_wait_ms", s.max_wait.count()},
        {"free_space_check_interval_ms", s.free_space_check_interval.count()},
        {"min_free_bytes", s.min_free_bytes},
    };
}

nlohmann::json videoJson(const SidecarContent& c) {
    nlohmann::json files = nlohmann::json::array();
    for (const VideoFileRecord& v : c.videos) {
        files.push_back({{"file", v.file.filename().string()},
                         {"role", v.role},
                         {"codec", v.codec},
                         {"pixel_format", v.pixel_format},
                         {"frames", v.frames},
                         {"last_pts_s", v.last_pts_s},
                         {"encode_ms_mean", v.encode_ms_mean}});
    }
    return {{"width_px", c.width_px},
            {"height_px", c.height_px},
            {"raw_channels", c.raw_channels},
            {"raw_bits", c.raw_bits},
            {"timebase", "presentation time = frame's source time - first_frame_source_time_s"},
            {"first_frame_source_time_s", c.first_frame_source_time_s
                                              ? nlohmann::json(*c.first_frame_source_time_s)
                                              : nlohmann::json(nullptr)},
            {"files", files}};
}

nlohmann::json statisticsJson(const SidecarContent& c) {
    return {
        {"frames_submitted", c.frames_submitted},
        {"frames_written", c.frames_written},
        {"frames_dropped", c.frames_dropped},
        {"telemetry_rows", c.telemetry_rows},
        {"rows_dropped", c.rows_dropped},
        {"events_written", c.events_written},
        {"waits_for_recorder", c.waits},
        {"wait_s_total", c.wait_s_total},
        {"source_fps_mean",
         c.source_rate.mean_interval_ms > 0.0 ? 1000.0 / c.source_rate.mean_interval_ms : 0.0},
        {"frame_interval_ms_mean", c.source_rate.mean_interval_ms},
        {"frame_interval_ms_min", c.source_rate.min_interval_ms},
        {"frame_interval_ms_max", c.source_rate.max_interval_ms},
        {"frame_interval_ms_stddev", c.source_rate.stddev_interval_ms},
        {"encode_ms_mean", c.encode_ms_mean},
    };
}

std::string toText(const SidecarContent& c) {
    nlohmann::json j;
    j["software"] = {{"name", "microsteer"}, {"version", kVersion}};
    j["complete"] = c.end_time.has_value();
    j["start_time_utc"] = isoUtc(c.start_time);
    j["end_time_utc"] = c.end_time ? nlohmann::json(isoUtc(*c.end_time)) : nlohmann::json(nullptr);
    if (c.end_time) {
        j["duration_s"] = std::chrono::duration<double>(*c.end_time - c.start_time).count();
    }
    j["source"] = c.settings.source_description;
    j["simulation"] = c.simulation;
    j["recording"] = recordingJson(c.settings);
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : c.files)
        files.push_back(f.filename().string());
    j["files"] = files;
    j["video"] = videoJson(c);
    j["settings"] = parsedOrText(c.settings_json);
    j["calibration"] = parsedOrText(c.settings.calibration_json);
    j["statistics"] = statisticsJson(c);
    j["error"] = c.error ? nlohmann::json(*c.error) : nlohmann::json(nullptr);
    return j.dump(2) + '\n';
}

// Writes all of `text` at offset 0 of `fd`; 0 or the errno.
int writeAll(int fd, std::string_view text) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n =
            ::pwrite(fd, text.data() + done, text.size() - done, static_cast<off_t>(done));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return n < 0 ? errno : EIO;
        done += static_cast<std::size_t>(n);
    }
    return 0;
}

Error writeError(const std::filesystem::path& path, int err) {
    return makeError(ErrorCategory::Fatal, "writing " + path.string() + " failed: " +
                                               (err == ENOSPC ? std::string("the disk is full")
                                                              : std::string(std::strerror(err))));
}

}  // namespace

std::string isoUtc(std::chrono::system_clock::time_point t) {
    const std::time_t tt = std::chrono::system_clock::to_time_t(t);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

Result<SidecarFile> SidecarFile::create(const std::filesystem::path& path,
                                        const SidecarContent& content) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        return makeError(ErrorCategory::Fatal,
                         "cannot create " + path.string() + ": " + std::strerror(errno));
    }
    const int err = writeAll(fd, toText(content));
    // Blocks for the final version, past the end of the file (its size does not change).
    // Best effort: a file system without fallocate still gets the atomic rewrite.
    (void)::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, kReservedBytes);
    ::close(fd);
    if (err != 0)
        return writeError(path, err);
    return SidecarFile(path);
}

Result<void> SidecarFile::rewrite(const SidecarContent& content) const {
    const std::string text = toText(content);
    std::filesystem::path tmp = path_;
    tmp += ".tmp";
    int err = 0;
    if (const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        fd >= 0) {
        err = writeAll(fd, text);
        ::close(fd);
        if (err == 0 && ::rename(tmp.c_str(), path_.c_str()) == 0)
            return {};
        if (err == 0)
            err = errno;
    } else {
        err = errno;
    }
    ::unlink(tmp.c_str());
    if (err != ENOSPC && err != EDQUOT)
        return writeError(tmp, err);
    // The disk is full: overwrite the start version in the room reserved for this.
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0)
        return writeError(path_, errno);
    err = writeAll(fd, text);
    if (err == 0 && ::ftruncate(fd, static_cast<off_t>(text.size())) != 0)
        err = errno;
    ::close(fd);
    if (err != 0)
        return writeError(path_, err);
    return {};
}

}  // namespace microsteer::record
