#include "Sidecar.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <system_error>

#include "microsteer/core/Version.h"

namespace microsteer::record {

namespace {

nlohmann::json parsedOrText(const std::string& text) {
    if (text.empty())
        return nullptr;
    auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded())
        return text;  // keep what we were given rather than lose it
    return j;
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

Result<void> writeSidecar(const std::filesystem::path& path, const SidecarContent& c) {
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
    const RecordingSettings& s = c.settings;
    j["recording"] = {
        {"folder", s.folder.string()},
        {"format", std::string(toString(s.format))},
        {"annotated_video", s.annotated_video},
        {"raw_video", s.raw_video},
        {"container_fps", s.container_fps},
        {"telemetry_csv", s.telemetry_csv},
        {"tracks_csv", s.tracks_csv},
        {"queue_capacity", s.queue_capacity},
        {"flush_interval_ms", s.flush_interval.count()},
        {"min_free_bytes", s.min_free_bytes},
    };
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : c.files)
        files.push_back(f.filename().string());
    j["files"] = files;
    j["video"] = {
        {"width_px", c.width_px}, {"height_px", c.height_px}, {"raw_channels", c.raw_channels}};
    j["settings"] = parsedOrText(c.settings_json);
    j["calibration"] = parsedOrText(s.calibration_json);
    j["statistics"] = {
        {"frames_submitted", c.frames_submitted},
        {"frames_written", c.frames_written},
        {"frames_dropped", c.frames_dropped},
        {"source_fps_mean",
         c.source_rate.mean_interval_ms > 0.0 ? 1000.0 / c.source_rate.mean_interval_ms : 0.0},
        {"frame_interval_ms_mean", c.source_rate.mean_interval_ms},
        {"frame_interval_ms_min", c.source_rate.min_interval_ms},
        {"frame_interval_ms_max", c.source_rate.max_interval_ms},
        {"frame_interval_ms_stddev", c.source_rate.stddev_interval_ms},
        {"encode_ms_mean", c.encode_ms_mean},
    };
    j["error"] = c.error ? nlohmann::json(*c.error) : nlohmann::json(nullptr);

    std::filesystem::path tmp = path;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) {
            return makeError(ErrorCategory::Fatal,
                             "cannot create " + tmp.string() + ": " + std::strerror(errno));
        }
        out << j.dump(2) << '\n';
        out.flush();
        if (!out) {
            return makeError(ErrorCategory::Fatal,
                             "writing " + tmp.string() + " failed: is the disk full?");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        return makeError(ErrorCategory::Fatal, "cannot rename " + tmp.string() + " to " +
                                                   path.string() + ": " + ec.message());
    }
    return {};
}

}  // namespace microsteer::record
