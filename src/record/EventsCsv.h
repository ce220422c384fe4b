#pragma once
// The device events of a recording, <stem>-events.csv: one row per event of the session's
// device event log (core/DeviceEventLog.h), in sequence order, beside the telemetry.
// Columns: sequence, utc (wall clock, ms), steady_s (the loop's steady clock, the clock of
// LoopFault::at and of the frames' capture times), since_start_s (steady seconds since the
// recording started; negative for events from before it, e.g. the devices' opening), device,
// operation, severity, text, truncated (1 when the log cut the text). Texts are quoted as CSV
// (RFC 4180). Rows reach the OS at each commit(), as CsvFile does: a full disk fails the
// commit, and the file ends with its last committed row.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "CsvFile.h"
#include "microsteer/core/DeviceEvent.h"

namespace microsteer::record {

class EventsCsv {
  public:
    static Result<EventsCsv> create(const std::filesystem::path& stem, SteadyTime start);

    void add(std::span<const DeviceEvent> events);
    Result<void> commit();
    Result<void> close();

    std::uint64_t rowsWritten() const { return rows_written_; }
    const std::filesystem::path& path() const { return file_.path(); }

  private:
    EventsCsv(CsvFile file, SteadyTime start) : file_(std::move(file)), start_(start) {}

    CsvFile file_;
    SteadyTime start_;
    std::uint64_t rows_pending_{0};
    std::uint64_t rows_written_{0};
    std::string line_;
};

}  // namespace microsteer::record
