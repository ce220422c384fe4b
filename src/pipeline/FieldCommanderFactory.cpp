#include "microsteer/pipeline/FieldCommanderFactory.h"

#include <stdexcept>
#include <string>

namespace microsteer::pipeline {

namespace {

Result<coils::FieldCommander> makeFor(const CoilSettings& settings,
                                      const coils::AcceptedCurrents& accepted) {
    if (Result<void> valid = settings.limits.validate(); !valid)
        return valid.error();
    coils::ActuationModel model = coils::ActuationModel::idealHelmholtz();
    if (!settings.calibration_file.empty()) {
        Result<coils::ActuationModel> loaded =
            coils::ActuationModel::fromJsonFile(settings.calibration_file);
        if (!loaded)
            return loaded.error();
        model = std::move(loaded.value());
    }
    try {
        return coils::FieldCommander(
            std::move(model), settings.limits.narrowedTo(accepted.max_abs_A),
            coils::CameraToCoilFrame(settings.camera_rotation_deg, settings.camera_mirror),
            accepted.encoding);
    } catch (const std::invalid_argument& e) {
        return makeError(ErrorCategory::InvalidArgument, std::string("coil limits: ") + e.what());
    }
}

}  // namespace

Result<coils::FieldCommander> makeFieldCommander(const CoilSettings& settings) {
    return makeFor(settings, coils::AcceptedCurrents{});
}

Result<coils::FieldCommander> makeFieldCommander(const CoilSettings& settings,
                                                 const coils::CoilDriver& coils) {
    return makeFor(settings, coils.acceptedCurrents());
}

coils::FieldCommander makeFieldCommanderOrThrow(const CoilSettings& settings,
                                                const coils::CoilDriver& coils) {
    Result<coils::FieldCommander> commander = makeFieldCommander(settings, coils);
    if (!commander)
        throw std::invalid_argument("coil settings: " + commander.error().message);
    return std::move(commander.value());
}

}  // namespace microsteer::pipeline
