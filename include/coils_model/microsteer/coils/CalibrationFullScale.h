#pragma once
// The SerialTransfer firmware's duty full scale from a coil calibration file: the optional key
// "full_scale_A", one number for every coil or six (host channel order +x, -x, +y, -y, +z, -z),
// each the current the coil carries at duty 1 (docs/coils.md, "Duty cycle").

#include <filesystem>
#include <optional>
#include <string>

#include "microsteer/core/Coils.h"
#include "microsteer/core/Result.h"

namespace microsteer::coils {

inline constexpr const char* kFullScaleKey = "full_scale_A";

// nullopt when the file has no such key; an Error naming the file, the key and the coil for a
// value that is not a positive finite number, or an array that is not six of them.
Result<std::optional<CoilCurrents_A>> fullScaleFromCalibrationJson(const std::string& text,
                                                                   const std::string& source);
Result<std::optional<CoilCurrents_A>> fullScaleFromCalibrationFile(
    const std::filesystem::path& path);

}  // namespace microsteer::coils
