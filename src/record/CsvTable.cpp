#include "microsteer/record/CsvTable.h"

#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>

namespace microsteer::record {

namespace {

std::vector<std::string> splitLine(const std::string& line) {
    std::vector<std::string> cells;
    std::string cell;
    for (char c : line) {
        if (c == ',') {
            cells.push_back(std::move(cell));
            cell.clear();
        } else if (c != '\r') {
            cell.push_back(c);
        }
    }
    cells.push_back(std::move(cell));
    return cells;
}

}  // namespace

Result<CsvTable> CsvTable::read(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return makeError(ErrorCategory::InvalidArgument,
                         "cannot open CSV " + path.string() + ": check the path");
    }
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string all = buffer.str();
    CsvTable table;
    std::size_t pos = 0;
    bool first = true;
    while (pos < all.size()) {
        const std::size_t end = all.find('\n', pos);
        // A line without its newline was cut by a crash: not a whole row.
        if (end == std::string::npos)
            break;
        const std::string line = all.substr(pos, end - pos);
        pos = end + 1;
        if (line.empty())
            continue;
        auto cells = splitLine(line);
        if (first) {
            table.header_ = std::move(cells);
            first = false;
            continue;
        }
        if (cells.size() != table.header_.size()) {
            return makeError(ErrorCategory::Protocol, "CSV " + path.string() + " row " +
                                                          std::to_string(table.cells_.size() + 1) +
                                                          " has " + std::to_string(cells.size()) +
                                                          " cells, the header " +
                                                          std::to_string(table.header_.size()));
        }
        table.cells_.push_back(std::move(cells));
    }
    if (first) {
        return makeError(ErrorCategory::Protocol, "CSV " + path.string() + " has no header line");
    }
    return table;
}

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
    for (std::size_t i = 0; i < header_.size(); ++i) {
        if (header_[i] == name)
            return i;
    }
    return std::nullopt;
}

double CsvTable::number(std::size_t row, std::size_t col) const {
    const std::string& s = cells_[row][col];
    double v = std::numeric_limits<double>::quiet_NaN();
    if (s.empty())
        return v;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc{})
        return std::numeric_limits<double>::quiet_NaN();
    return v;
}

}  // namespace microsteer::record
