#include "microsteer/pipeline/FieldScript.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string_view>

namespace microsteer::pipeline {

namespace {

constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos)
        return {};
    const auto last = s.find_last_not_of(" \t\r");
    return s.substr(first, last - first + 1);
}

std::optional<double> parseNumber(std::string_view field) {
    field = trim(field);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (field.empty() || ec != std::errc{} || end != field.data() + field.size() ||
        !std::isfinite(v))
        return std::nullopt;
    return v;
}

std::vector<std::string_view> splitCells(std::string_view line) {
    std::vector<std::string_view> cells;
    while (true) {
        const auto comma = line.find(',');
        cells.push_back(trim(line.substr(0, comma)));
        if (comma == std::string_view::npos)
            return cells;
        line.remove_prefix(comma + 1);
    }
}

Error scriptError(const std::string& where, const std::string& what) {
    return makeError(ErrorCategory::InvalidArgument, where + ": " + what);
}

// What every action must satisfy, whichever format it came in.
std::optional<std::string> checkAction(const FieldAction& a) {
    if (a.t_s < 0.0)
        return "the time must be >= 0 s";
    if (a.kind == FieldActionKind::Rolling) {
        const RotatingFieldWaveform& w = a.waveform;
        if (w.amplitude_mT < 0.0 || w.amplitude_mT > 50.0)
            return "amplitude_mT must be in [0, 50]";
        if (w.frequency_Hz < 0.0 || w.frequency_Hz > 1000.0)
            return "frequency_Hz must be in [0, 1000]";
        if (w.gamma_rad < 0.0 || w.gamma_rad > kPi)
            return "gamma_deg must be in [0, 180]";
        if (w.psi_rad < 0.0 || w.psi_rad > kPi / 2.0)
            return "psi_deg must be in [0, 90]";
    }
    if (a.kind == FieldActionKind::Uniform) {
        const FieldVector_mT& b = a.field_mT;
        if (std::sqrt(b.x * b.x + b.y * b.y + b.z * b.z) > 50.0)
            return "the field must be at most 50 mT";
    }
    return std::nullopt;
}

// Order, count and the final `end`, once all actions are read.
Result<FieldScript> finish(FieldScript script, const std::string& name) {
    if (script.actions.empty())
        return scriptError(name, "no actions (the script must end with an 'end' action)");
    for (std::size_t i = 1; i < script.actions.size(); ++i) {
        if (!(script.actions[i].t_s > script.actions[i - 1].t_s)) {
            return scriptError(name + " line " + std::to_string(script.actions[i].line),
                               "times must increase (" + std::to_string(script.actions[i].t_s) +
                                   " s after " + std::to_string(script.actions[i - 1].t_s) + " s)");
        }
    }
    if (script.actions.back().kind != FieldActionKind::End)
        return scriptError(name,
                           "the last action must be 'end' (a script must not leave the "
                           "field on by running out of lines)");
    script.name = name;
    return script;
}

// One CSV line (already split) into an action; nullopt and a message on a bad line.
Result<FieldAction> csvAction(const std::vector<std::string_view>& cells, int line,
                              const std::string& where) {
    FieldAction a;
    a.line = line;
    const auto t = parseNumber(cells[0]);
    if (!t)
        return scriptError(where, "the first cell must be the time in seconds, got '" +
                                      std::string(cells[0]) + "'");
    a.t_s = *t;
    const std::string_view kind = cells.size() > 1 ? cells[1] : std::string_view{};
    std::vector<double> numbers;
    for (std::size_t i = 2; i < cells.size(); ++i) {
        if (cells[i].empty())
            continue;  // a spreadsheet pads rows with empty cells
        const auto v = parseNumber(cells[i]);
        if (!v)
            return scriptError(where, "'" + std::string(cells[i]) + "' is not a number");
        numbers.push_back(*v);
    }
    const auto count = [&](std::size_t lo, std::size_t hi, const char* what) -> Result<void> {
        if (numbers.size() < lo || numbers.size() > hi)
            return scriptError(where, std::string(kind) + " takes " + what + ", got " +
                                          std::to_string(numbers.size()) + " numbers");
        return {};
    };
    if (kind == "uniform") {
        if (Result<void> c = count(3, 3, "bx_mT,by_mT,bz_mT"); !c)
            return c.error();
        a.kind = FieldActionKind::Uniform;
        a.field_mT = {numbers[0], numbers[1], numbers[2]};
    } else if (kind == "rolling") {
        if (Result<void> c =
                count(3, 5, "amplitude_mT,frequency_Hz,alpha_deg[,gamma_deg[,psi_deg]]");
            !c)
            return c.error();
        a.kind = FieldActionKind::Rolling;
        a.waveform = {numbers[0], numbers[1], degToRad(numbers[2]),
                      degToRad(numbers.size() > 3 ? numbers[3] : 90.0),
                      degToRad(numbers.size() > 4 ? numbers[4] : 90.0)};
    } else if (kind == "off" || kind == "end") {
        if (Result<void> c = count(0, 0, "no numbers"); !c)
            return c.error();
        a.kind = kind == "off" ? FieldActionKind::Off : FieldActionKind::End;
    } else {
        return scriptError(where, "unknown action '" + std::string(kind) +
                                      "' (valid: uniform, rolling, off, end)");
    }
    if (const auto bad = checkAction(a))
        return scriptError(where, *bad);
    return a;
}

}  // namespace

Result<FieldScript> parseFieldScriptCsv(const std::string& text_in, const std::string& name) {
    std::string_view text = text_in;
    if (text.starts_with(kUtf8ByteOrderMark))
        text.remove_prefix(kUtf8ByteOrderMark.size());
    FieldScript script;
    bool header_allowed = true;
    for (int number = 1; !text.empty(); ++number) {
        const auto newline = text.find('\n');
        std::string_view line = text.substr(0, newline);
        text = newline == std::string_view::npos ? std::string_view{} : text.substr(newline + 1);
        line = trim(line.substr(0, line.find('#')));
        if (line.empty())
            continue;
        const std::vector<std::string_view> cells = splitCells(line);
        const bool first_is_word =
            !cells[0].empty() && std::isalpha(static_cast<unsigned char>(cells[0].front()));
        if (header_allowed && first_is_word) {
            header_allowed = false;
            continue;
        }
        header_allowed = false;
        if (script.actions.size() >= kMaxFieldScriptActions)
            return scriptError(name,
                               "more than " + std::to_string(kMaxFieldScriptActions) + " actions");
        Result<FieldAction> a = csvAction(cells, number, name + " line " + std::to_string(number));
        if (!a)
            return a.error();
        script.actions.push_back(a.value());
    }
    return finish(std::move(script), name);
}

Result<FieldScript> parseFieldScriptJson(const std::string& text, const std::string& name) {
    using nlohmann::json;
    FieldScript script;
    try {
        const json root = json::parse(text);
        if (!root.is_object() || !root.contains("actions") || !root.at("actions").is_array())
            return scriptError(name, "expected an object with an \"actions\" array");
        const json& actions = root.at("actions");
        if (actions.size() > kMaxFieldScriptActions)
            return scriptError(name,
                               "more than " + std::to_string(kMaxFieldScriptActions) + " actions");
        int index = 0;
        for (const json& j : actions) {
            ++index;
            const std::string where = name + " action " + std::to_string(index);
            if (!j.is_object() || !j.contains("t_s") || !j.contains("action"))
                return scriptError(where, "needs \"t_s\" and \"action\"");
            // The same rules as a CSV line: build that line and parse it.
            std::vector<std::string> cells{j.at("t_s").dump(), j.at("action").get<std::string>()};
            const std::string kind = cells[1];
            const auto keys =
                kind == "uniform"   ? std::vector<const char*>{"bx_mT", "by_mT", "bz_mT"}
                : kind == "rolling" ? std::vector<const char*>{"amplitude_mT", "frequency_Hz",
                                                               "alpha_deg", "gamma_deg", "psi_deg"}
                                    : std::vector<const char*>{};
            for (const auto& [key, value] : j.items()) {
                const bool known = key == "t_s" || key == "action" ||
                                   std::find(keys.begin(), keys.end(), key) != keys.end();
                if (!known)
                    return scriptError(where, "unknown key \"" + key + "\" for " + kind);
            }
            for (const char* key : keys)
                cells.push_back(j.contains(key) ? j.at(key).dump() : std::string{});
            const std::vector<std::string_view> views(cells.begin(), cells.end());
            Result<FieldAction> a = csvAction(views, index, where);
            if (!a)
                return a.error();
            script.actions.push_back(a.value());
        }
    } catch (const json::exception& e) {
        return scriptError(name, std::string("not valid JSON: ") + e.what());
    }
    return finish(std::move(script), name);
}

Result<FieldScript> readFieldScript(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCategory::InvalidArgument, "script '" + name + "': cannot open it");
    std::string text(kMaxFieldScriptBytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFieldScriptBytes)
        return scriptError("script '" + name + "'", "larger than 4 MiB");
    return path.extension() == ".json" ? parseFieldScriptJson(text, name)
                                       : parseFieldScriptCsv(text, name);
}

}  // namespace microsteer::pipeline
