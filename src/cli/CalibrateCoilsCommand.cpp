// calibrate-coils: fits the actuation matrix from Hall-probe measurements and writes the
// calibration file that ActuationModel::fromJsonFile reads.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ArgParser.h"
#include "Commands.h"
#include "ProgressLine.h"
#include "microsteer/coils/ActuationModel.h"
#include "microsteer/coils/CalibrationFit.h"

namespace microsteer::cli {

namespace {

using coils::CalibrationRow;

// Column k of the CSV feeds value k: i1..i6 (A, channel order +x,-x,+y,-y,+z,-z), bx, by, bz (mT).
constexpr std::array<const char*, 9> kColumns{"i1", "i2", "i3", "i4", "i5", "i6", "bx", "by", "bz"};
constexpr std::array<const char*, 9> kUnits{"_a", "_a",  "_a",  "_a", "_a",
                                            "_a", "_mt", "_mt", "_mt"};

std::string trim(std::string_view s) {
    const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
    while (!s.empty() && space(static_cast<unsigned char>(s.front())))
        s.remove_prefix(1);
    while (!s.empty() && space(static_cast<unsigned char>(s.back())))
        s.remove_suffix(1);
    return std::string(s);
}

std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = line.find(',', start);
        cells.push_back(trim(std::string_view(line).substr(start, comma - start)));
        if (comma == std::string::npos)
            return cells;
        start = comma + 1;
    }
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// Index of value k for each header cell ("i1" or "i1_A", any case), or an error message.
std::optional<std::string> mapHeader(const std::vector<std::string>& header,
                                     std::array<std::size_t, 9>& column_of) {
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
        const std::string bare = kColumns[k];
        const std::string with_unit = bare + kUnits[k];
        const auto it = std::find_if(header.begin(), header.end(), [&](const std::string& h) {
            const std::string l = lower(h);
            return l == bare || l == with_unit;
        });
        if (it == header.end())
            return "the header has no column '" + bare + "' (or '" + with_unit +
                   "'); expected i1_A,...,i6_A,bx_mT,by_mT,bz_mT";
        column_of[k] = static_cast<std::size_t>(it - header.begin());
    }
    return std::nullopt;
}

struct CsvRead {
    std::vector<CalibrationRow> rows;
    std::string error;  // empty on success
};

CsvRead readMeasurements(const std::filesystem::path& path, ProgressLine& progress) {
    CsvRead result;
    std::ifstream in(path);
    if (!in) {
        result.error = path.string() + ": cannot open the measurements file";
        return result;
    }
    std::string line;
    std::size_t line_no = 0;
    std::optional<std::vector<std::string>> header;
    std::array<std::size_t, 9> column_of{};
    while (std::getline(in, line)) {
        ++line_no;
        const std::string content = trim(line);
        if (content.empty() || content.front() == '#')
            continue;
        const std::vector<std::string> cells = splitCsv(content);
        const std::string where = path.string() + ":" + std::to_string(line_no) + ": ";
        if (!header) {
            if (auto problem = mapHeader(cells, column_of)) {
                result.error = where + *problem;
                return result;
            }
            header = cells;
            continue;
        }
        if (cells.size() != header->size()) {
            result.error = where + std::to_string(cells.size()) + " values, the header has " +
                           std::to_string(header->size());
            return result;
        }
        std::array<double, 9> values{};
        for (std::size_t k = 0; k < kColumns.size(); ++k) {
            const std::string& text = cells[column_of[k]];
            const auto [ptr, ec] =
                std::from_chars(text.data(), text.data() + text.size(), values[k]);
            if (ec != std::errc{} || ptr != text.data() + text.size() ||
                !std::isfinite(values[k])) {
                result.error = where + "column '" + (*header)[column_of[k]] +
                               "' is not a finite number: '" + text + "'";
                return result;
            }
        }
        CalibrationRow row;
        for (std::size_t c = 0; c < kCoilCount; ++c)
            row.currents_A[c] = values[c];
        row.field_mT = FieldVector_mT{values[6], values[7], values[8]};
        result.rows.push_back(row);
        progress.advance();
    }
    if (!header)
        result.error = path.string() + ": no header line (i1_A,...,i6_A,bx_mT,by_mT,bz_mT)";
    return result;
}

double positiveOption(const ArgParser& args, const std::string& name) {
    const double v = args.getDouble(name);
    if (!(v > 0.0))
        throw UsageError("calibrate-coils: --" + name + " must be above 0");
    return v;
}

// --max-condition, --max-residual-mT and --min-rows.
coils::CalibrationFitOptions readFitOptions(const ArgParser& args) {
    coils::CalibrationFitOptions options;
    options.max_condition = positiveOption(args, "max-condition");
    if (args.given("max-residual-mT"))
        options.max_residual_mT = positiveOption(args, "max-residual-mT");
    const long long min_rows = args.getInt("min-rows");
    if (min_rows < static_cast<long long>(kCoilCount))
        throw UsageError("calibrate-coils: --min-rows must be at least 6 (six unknowns per axis)");
    options.min_rows = static_cast<std::size_t>(min_rows);
    return options;
}

// The fit's residuals, condition numbers and matrix, for the person at the probe.
void printFitReport(std::ostream& out, const coils::FitReport& report,
                    const std::filesystem::path& csv) {
    out << std::setprecision(4) << "calibrate-coils: " << report.rows << " rows from "
        << csv.string() << "\n  RMS residual  Bx " << report.residual_rms_mT[0] << " mT   By "
        << report.residual_rms_mT[1] << " mT   Bz " << report.residual_rms_mT[2]
        << " mT   (RMS field " << report.field_rms_mT << " mT)\n  condition number "
        << report.condition_number << " (applied currents: " << report.design_condition_number
        << ")\n  M (mT/A), columns +x -x +y -y +z -z:\n";
    for (int r = 0; r < 3; ++r) {
        out << "    "
            << "xyz"[r] << ":";
        for (int c = 0; c < static_cast<int>(kCoilCount); ++c)
            out << " " << std::setw(9) << report.matrix_mT_per_A(r, c);
        out << "\n";
    }
}

}  // namespace

int calibrateCoilsCommand(const CommandArgs& argv, std::ostream& out, std::ostream& err) {
    ArgParser args("calibrate-coils",
                   "Fit the 3x6 actuation matrix (mT/A) by least squares from Hall-probe "
                   "measurements and write the calibration file.");
    args.positional("measurements.csv",
                    "CSV with a header i1_A,...,i6_A,bx_mT,by_mT,bz_mT (i1..i6,bx,by,bz also "
                    "accepted; any column order; '#' lines are comments). Coils in channel order "
                    "+x,-x,+y,-y,+z,-z.")
        .option("out", "calibration.json", "where to write the calibration (required)")
        .option("max-residual-mT", "X",
                "refuse when any axis' RMS residual exceeds X mT (default: 5 % of the RMS field)")
        .option("max-condition", "C", "refuse when the fitted matrix's condition number exceeds C",
                "100")
        .option("min-rows", "N", "refuse with fewer than N rows", "12");
    if (!args.parse(argv, out))
        return 0;
    if (!args.given("out"))
        throw UsageError("calibrate-coils: --out calibration.json is required");

    const coils::CalibrationFitOptions options = readFitOptions(args);

    const std::filesystem::path csv = args.get("measurements.csv");
    // A Hall-probe log can hold hours of samples: rows read, on a terminal only (stderr).
    ProgressLine progress(err, "calibrate-coils: rows read", 0,
                          ProgressLine::isTerminal(STDERR_FILENO));
    const CsvRead read = readMeasurements(csv, progress);
    progress.finish();
    if (!read.error.empty()) {
        err << "calibrate-coils: " << read.error << "\n";
        return 1;
    }
    const auto fit = coils::fitActuationMatrix(read.rows, options);
    if (!fit) {
        err << "calibrate-coils: " << csv.string() << ": " << fit.error().message << "\n";
        return 1;
    }
    const coils::FitReport& report = fit.value();
    const auto model = coils::ActuationModel::fromMatrix(report.matrix_mT_per_A, csv.string());
    if (!model) {
        err << "calibrate-coils: " << model.error().message << "\n";
        return 1;
    }

    printFitReport(out, report, csv);

    nlohmann::ordered_json doc = nlohmann::ordered_json::parse(model->toJson());
    doc["fit"] = {{"measurements", csv.filename().string()},
                  {"rows", report.rows},
                  {"residual_rms_mT", report.residual_rms_mT},
                  {"field_rms_mT", report.field_rms_mT},
                  {"design_condition_number", report.design_condition_number}};
    const std::filesystem::path out_path = args.get("out");
    std::ofstream file(out_path);
    file << doc.dump(2) << "\n";
    file.close();
    if (!file) {
        err << "calibrate-coils: " << out_path.string() << ": cannot write the calibration file\n";
        return 1;
    }
    out << "  wrote " << out_path.string() << "\n";
    return 0;
}

}  // namespace microsteer::cli
