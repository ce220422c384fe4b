#pragma once
// The JSON sidecar of a recording: settings, calibration, source, version, times, what each
// video file holds and the frame-rate statistics. Written when the recording starts
// (complete: false) and rewritten when it stops (complete: true, with the error that stopped
// it, if any), atomically: a crash leaves the start version, never half a file. The space for
// the final version is reserved at the start, so a full disk cannot keep the final version
// (and the error) from being written.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "microsteer/core/Result.h"
#include "microsteer/record/RecordingSettings.h"

namespace microsteer::record {

struct FrameRateStatistics {
    std::uint64_t intervals{0};
    double mean_interval_ms{0.0};
    double min_interval_ms{0.0};
    double max_interval_ms{0.0};
    double stddev_interval_ms{0.0};
};

// One video file of the recording as it is on disk.
struct VideoFileRecord {
    std::filesystem::path file;
    std::string role;          // "annotated" | "raw"
    std::string codec;         // FFmpeg's encoder name
    std::string pixel_format;  // as stored, e.g. "gray", "yuvj420p"
    std::uint64_t frames{0};
    double last_pts_s{0.0};
    double encode_ms_mean{0.0};  // per frame, on this file's encoder thread
};

struct SidecarContent {
    RecordingSettings settings;
    std::string settings_json;
    std::chrono::system_clock::time_point start_time{};
    std::optional<std::chrono::system_clock::time_point> end_time;
    std::vector<std::filesystem::path> files;
    bool simulation{false};
    int width_px{0};
    int height_px{0};
    int raw_channels{0};
    int raw_bits{0};
    // Source time of the first frame with video: presentation time 0 in the videos.
    std::optional<double> first_frame_source_time_s;
    std::vector<VideoFileRecord> videos;
    std::uint64_t frames_submitted{0};
    std::uint64_t frames_written{0};
    std::uint64_t frames_dropped{0};
    std::uint64_t telemetry_rows{0};
    std::uint64_t rows_dropped{0};
    std::uint64_t events_written{0};  // rows of the events CSV
    // WaitForRecorder: how often and how long submit() waited for the encoders.
    std::uint64_t waits{0};
    double wait_s_total{0.0};
    FrameRateStatistics source_rate{};  // from the frames' source time
    double encode_ms_mean{0.0};         // the slower file's
    std::optional<std::string> error;
};

class SidecarFile {
  public:
    // Writes the start version and reserves room for the final one.
    static Result<SidecarFile> create(const std::filesystem::path& path,
                                      const SidecarContent& content);
    // Replaces the file with `content`: a temporary file renamed over it; when the disk is
    // full, in place, in the room reserved at the start.
    Result<void> rewrite(const SidecarContent& content) const;
    const std::filesystem::path& path() const { return path_; }

  private:
    explicit SidecarFile(std::filesystem::path path) : path_(std::move(path)) {}
    std::filesystem::path path_;
};

// "2026-12-13T01:45:02Z"
std::string isoUtc(std::chrono::system_clock::time_point t);

}  // namespace microsteer::record
