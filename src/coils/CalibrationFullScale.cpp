#include "microsteer/coils/CalibrationFullScale.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace microsteer::coils {

namespace {

Error invalid(const std::string& source, const std::string& what) {
    return makeError(ErrorCategory::InvalidArgument,
                     source + ": key \"" + std::string(kFullScaleKey) + "\" " + what);
}

}  // namespace

Result<std::optional<CoilCurrents_A>> fullScaleFromCalibrationJson(const std::string& text,
                                                                   const std::string& source) {
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object())
        return makeError(ErrorCategory::InvalidArgument, source + ": not a JSON object");
    if (!doc.contains(kFullScaleKey))
        return std::optional<CoilCurrents_A>{};
    const nlohmann::json& v = doc[kFullScaleKey];
    CoilCurrents_A out{};
    if (v.is_number()) {
        out.fill(v.get<double>());
    } else if (v.is_array() && v.size() == kCoilCount) {
        for (std::size_t i = 0; i < kCoilCount; ++i) {
            if (!v[i].is_number())
                return invalid(source, "coil " + std::to_string(i) + " is not a number");
            out[i] = v[i].get<double>();
        }
    } else {
        return invalid(source, "must be a number or an array of 6 numbers (A at duty 1)");
    }
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        if (!std::isfinite(out[i]) || out[i] <= 0.0) {
            return invalid(source, "coil " + std::to_string(i) + " is " + std::to_string(out[i]) +
                                       " A; a full-scale current must be positive and finite");
        }
    }
    return std::optional<CoilCurrents_A>{out};
}

Result<std::optional<CoilCurrents_A>> fullScaleFromCalibrationFile(
    const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) {
        return makeError(ErrorCategory::InvalidArgument,
                         path.string() + ": cannot open the calibration file");
    }
    std::ostringstream text;
    text << in.rdbuf();
    return fullScaleFromCalibrationJson(text.str(), path.string());
}

}  // namespace microsteer::coils
