#pragma once
// What the recorder reports while it runs (GUI: elapsed time, file size, drops) and after.
// After stop() the counts are exactly what the files hold, and the sidecar says the same.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "microsteer/core/Result.h"

namespace microsteer::record {

struct RecorderStatus {
    bool recording{false};  // false once stopped or after an error
    // Camera frames handed to submit() while recording.
    std::uint64_t frames_submitted{0};
    // Frames in every video file, on disk (0 without video).
    std::uint64_t frames_written{0};
    // Frames whose video was not written: the recorder was behind a live source
    // (Backpressure::DropVideoFrames), or the recording stopped before they were encoded.
    std::uint64_t frames_dropped{0};
    // Telemetry rows on disk: one per camera frame, video or not.
    std::uint64_t telemetry_rows{0};
    // Rows that could not be kept at all (the recorder fell minutes behind, or stopped).
    std::uint64_t rows_dropped{0};
    // Device events in the events CSV, and those that could not be kept (handed over after
    // the recording stopped, or while the disk refused writes).
    std::uint64_t events_written{0};
    std::uint64_t events_dropped{0};
    // Presentation time of the last frame on disk in every video file, s.
    double video_s{0.0};
    // Backpressure::WaitForRecorder: how often and how long submit() waited for the encoders.
    std::uint64_t waits{0};
    double wait_s_total{0.0};
    std::uintmax_t bytes_on_disk{0};  // all files of the recording
    std::chrono::duration<double> elapsed{0.0};
    std::vector<std::filesystem::path> files;
    // Set when recording stopped on its own (unwritable folder, disk full, encoder failure).
    std::optional<Error> last_error;
    // Mean time to draw (annotated), encode and write one frame, on the slower video's thread.
    double encode_ms_mean{0.0};
};

}  // namespace microsteer::record
