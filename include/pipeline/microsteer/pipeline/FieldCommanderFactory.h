#pragma once
// Builds the coil layer's FieldCommander from the session's coil settings: the calibration
// file (or ideal Helmholtz pairs), the current limits and the camera-to-coil frame.

#include "microsteer/coils/CoilDriver.h"
#include "microsteer/coils/FieldCommander.h"
#include "microsteer/core/Result.h"
#include "microsteer/pipeline/PipelineSettings.h"

namespace microsteer::pipeline {

// With the configured limits alone, exact currents (checks a configuration; the simulator).
Result<coils::FieldCommander> makeFieldCommander(const CoilSettings& settings);

// For the loop that drives `coils`: the effective limit per coil is min(configured, what the
// device accepts: an amplifier's HELLO), and the currents are quantised toward zero onto the
// device's wire (docs/coils.md, "Effective limit"). An error when a limit falls below the
// wire's resolution.
Result<coils::FieldCommander> makeFieldCommander(const CoilSettings& settings,
                                                 const coils::CoilDriver& coils);

// The same, for a loop's constructor: a refused setting throws std::invalid_argument whose
// text starts with "coil settings: ", which the CLI and the GUI show as it is.
coils::FieldCommander makeFieldCommanderOrThrow(const CoilSettings& settings,
                                                const coils::CoilDriver& coils);

}  // namespace microsteer::pipeline
