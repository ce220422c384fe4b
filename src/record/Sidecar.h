#pragma once
// The JSON sidecar of a recording: settings, calibration, source, version, times and the
// frame-rate statistics. Written when the recording starts (complete: false) and rewritten
// when it stops, atomically (a crash leaves the start version, never half a file).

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
    std::uint64_t frames_submitted{0};
    std::uint64_t frames_written{0};
    std::uint64_t frames_dropped{0};
    FrameRateStatistics source_rate{};  // from the frames' source time
    double encode_ms_mean{0.0};
    std::optional<std::string> error;
};

Result<void> writeSidecar(const std::filesystem::path& path, const SidecarContent& content);

// "2026-12-13T01:45:02Z"
std::string isoUtc(std::chrono::system_clock::time_point t);

}  // namespace microsteer::record
