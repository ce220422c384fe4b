#pragma once
// A timed sequence of field actions, as a lab writes it in a spreadsheet, played by the loop
// thread in scripted mode (FieldModePlayer). Read here, before the loop gets it: the loop
// never touches a file.
//
// CSV, one action a line (`#` comments, blank lines, an optional header of words, LF or CRLF):
//     t_s,uniform,bx_mT,by_mT,bz_mT
//     t_s,rolling,amplitude_mT,frequency_Hz,alpha_deg[,gamma_deg[,psi_deg]]
//     t_s,off
//     t_s,end
// JSON: {"actions": [{"t_s": 0, "action": "uniform", "bx_mT": 1, "by_mT": 0, "bz_mT": 0},
//                    {"t_s": 2, "action": "rolling", "amplitude_mT": 2, "frequency_Hz": 1.5,
//                     "alpha_deg": 90}, {"t_s": 6, "action": "end"}]}
// Times are seconds from the start of the script, strictly increasing; each action holds
// until the next; the last action must be `end` (a script never leaves the field on by
// running out of lines). gamma and psi default to 90°.

#include <filesystem>
#include <string>
#include <vector>

#include "microsteer/core/Coils.h"
#include "microsteer/core/Result.h"
#include "microsteer/core/RotatingField.h"

namespace microsteer::pipeline {

enum class FieldActionKind { Uniform = 1, Rolling, Off, End };

struct FieldAction {
    double t_s{0.0};
    FieldActionKind kind{FieldActionKind::Off};
    FieldVector_mT field_mT{};         // Uniform (lab frame)
    RotatingFieldWaveform waveform{};  // Rolling
    int line{0};                       // where it came from, for messages
};

struct FieldScript {
    std::string name;  // the file, for messages and the GUI
    std::vector<FieldAction> actions;
    double duration_s() const { return actions.empty() ? 0.0 : actions.back().t_s; }
};

// At most this many actions and this large a file (a script is a page, not a recording).
inline constexpr std::size_t kMaxFieldScriptActions = 100000;
inline constexpr std::size_t kMaxFieldScriptBytes = 4 * 1024 * 1024;

// Errors name the script and the line (CSV) or the action's index (JSON).
Result<FieldScript> parseFieldScriptCsv(const std::string& text, const std::string& name);
Result<FieldScript> parseFieldScriptJson(const std::string& text, const std::string& name);
// By extension: .json is JSON, anything else CSV.
Result<FieldScript> readFieldScript(const std::filesystem::path& path);

}  // namespace microsteer::pipeline
