#include "RecordingSidecar.h"

#include <string>

namespace microsteer::cli {

namespace fs = std::filesystem;

std::optional<fs::path> recordingSidecarOf(const fs::path& input) {
    std::string s = input.string();
    if (input.extension() == ".json")
        return fs::exists(input) ? std::optional<fs::path>(input) : std::nullopt;
    for (const char* tail : {"-raw", "-annotated"}) {
        const std::string stem = input.parent_path() / input.stem();
        const std::string t(tail);
        if (stem.size() > t.size() && stem.compare(stem.size() - t.size(), t.size(), t) == 0) {
            fs::path json = stem.substr(0, stem.size() - t.size()) + ".json";
            if (fs::exists(json))
                return json;
        }
    }
    fs::path json = s + ".json";
    if (fs::exists(json))
        return json;
    return std::nullopt;
}

}  // namespace microsteer::cli
