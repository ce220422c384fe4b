#pragma once
// The flags that `run` shares with other commands that open devices: source, coils, config.

#include <string>
#include <vector>

#include "ArgParser.h"
#include "microsteer/core/ImageToLab.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::cli {

// Declares --config, --source, --coils, --protocol, --baud, --um-per-px, --fps, --seed.
void addDeviceOptions(ArgParser& parser);
// Reads them over the defaults (and over the --config file when given). Throws UsageError.
pipeline::PipelineSettings settingsFromOptions(const ArgParser& parser);

// A path file: one "x,y" per line in micrometres in image axes (origin top-left, y down),
// '#' comments and a header line allowed. Throws UsageError naming the file and line.
std::vector<ImageMicrons> readPathFile(const std::string& path);

}  // namespace microsteer::cli
