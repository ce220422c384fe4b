#pragma once
// `run --mode ...` and the field parameters that go with each mode: parsed, checked against
// each other and against the settings' ranges (usage errors, exit 2), and the script read.

#include <memory>

#include "ArgParser.h"
#include "microsteer/pipeline/FieldScript.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::cli {

void addFieldModeOptions(ArgParser& p);

// Fills settings.field from the options (a --config's field section is the starting point)
// and returns the script for scripted mode (nullptr otherwise). Throws UsageError.
std::shared_ptr<const pipeline::FieldScript> fieldModeFromOptions(const ArgParser& p,
                                                                  pipeline::PipelineSettings& s);

}  // namespace microsteer::cli
