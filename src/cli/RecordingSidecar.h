#pragma once
// Whether an INPUT of microsteer-cli detect belongs to a microsteer recording: the sidecar
// <stem>.json beside <stem>-raw.avi, <stem>-annotated.mkv, <stem>.json or <stem> itself.

#include <filesystem>
#include <optional>

namespace microsteer::cli {

// The sidecar's path when it exists.
std::optional<std::filesystem::path> recordingSidecarOf(const std::filesystem::path& input);

}  // namespace microsteer::cli
