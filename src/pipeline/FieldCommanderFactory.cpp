#include "microsteer/pipeline/FieldCommanderFactory.h"

namespace microsteer::pipeline {

Result<coils::FieldCommander> makeFieldCommander(const CoilSettings& settings) {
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
    return coils::FieldCommander(
        std::move(model), settings.limits,
        coils::CameraToCoilFrame(settings.camera_rotation_deg, settings.camera_mirror));
}

}  // namespace microsteer::pipeline
