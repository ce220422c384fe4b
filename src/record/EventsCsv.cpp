#include "EventsCsv.h"

#include <cstdio>

namespace microsteer::record {

namespace {
constexpr std::string_view kHeader =
    "sequence,utc,steady_s,since_start_s,device,operation,severity,text,truncated\n";

// RFC 4180: a field with a comma, a quote or a line break is quoted, its quotes doubled.
void appendField(std::string& line, std::string_view field) {
    if (field.find_first_of(",\"\r\n") == std::string_view::npos) {
        line += field;
        return;
    }
    line += '"';
    for (char c : field) {
        if (c == '"')
            line += '"';
        line += c;
    }
    line += '"';
}
}  // namespace

Result<EventsCsv> EventsCsv::create(const std::filesystem::path& stem, SteadyTime start) {
    std::filesystem::path path = stem;
    path += "-events.csv";
    Result<CsvFile> file = CsvFile::create(path);
    if (!file)
        return file.error();
    EventsCsv csv(std::move(file.value()), start);
    // Written with the first rows (or at close): a disk that fills later fails a commit of
    // the running recording, reported as the telemetry's failures are.
    csv.file_.append(kHeader);
    return csv;
}

void EventsCsv::add(std::span<const DeviceEvent> events) {
    for (const DeviceEvent& e : events) {
        char times[96];
        std::snprintf(times, sizeof times, ",%.6f,%.6f,",
                      toSeconds(e.steady_time.time_since_epoch()),
                      toSeconds(e.steady_time - start_));
        line_ = std::to_string(e.sequence);
        line_ += ',';
        line_ += formatUtcMilliseconds(e.wall_time);
        line_ += times;
        appendField(line_, e.device.view());
        line_ += ',';
        appendField(line_, e.operation.view());
        line_ += ',';
        line_ += toString(e.severity);
        line_ += ',';
        appendField(line_, e.text.view());
        line_ += e.text.truncated() || e.device.truncated() ? ",1\n" : ",0\n";
        file_.append(line_);
        ++rows_pending_;
    }
}

Result<void> EventsCsv::commit() {
    if (!file_.hasPending())
        return {};
    if (Result<void> r = file_.commit(); !r) {
        rows_pending_ = 0;  // taken back whole: the file ends with its last committed row
        return r;
    }
    rows_written_ += rows_pending_;
    rows_pending_ = 0;
    return {};
}

Result<void> EventsCsv::close() {
    if (Result<void> r = commit(); !r)
        return r;
    return file_.close();
}

}  // namespace microsteer::record
