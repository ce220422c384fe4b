#include "microsteer/coils/FieldCommander.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace microsteer::coils {

namespace {

const CurrentLimits& validated(const CurrentLimits& limits) {
    if (auto ok = limits.validate(); !ok)
        throw std::invalid_argument(ok.error().message);
    return limits;
}

}  // namespace

FieldCommander::FieldCommander(ActuationModel model, const CurrentLimits& limits,
                               CameraToCoilFrame frame)
    : model_(std::move(model))
    , limits_(validated(limits))
    , frame_(frame)
    , limiter_(limits.max_abs_A)
    , slew_(limits.max_slew_A_per_s) {}

CommandedCurrents FieldCommander::command(const FieldVector_mT& desired_lab_mT,
                                          std::chrono::steady_clock::duration dt) {
    CommandedCurrents out;
    if (!std::isfinite(desired_lab_mT.x) || !std::isfinite(desired_lab_mT.y) ||
        !std::isfinite(desired_lab_mT.z)) {
        out.currents_A = zero();
        out.limit_scale = 0.0;
        out.limited = true;
        return out;
    }
    const LimitedCurrents limited =
        limiter_.limit(model_.currentsFor(frame_.toCoil(desired_lab_mT)));
    const SlewedCurrents slewed = slew_.step(limited.currents_A, dt);
    // The ramp stays between two currents that are within the limits, so this second pass only
    // ever removes a rounding ulp; it makes "never above the limit" depend on one component.
    out.currents_A = limiter_.limit(slewed.currents_A).currents_A;
    out.achieved_lab_mT = frame_.toLab(model_.fieldFor(out.currents_A));
    out.limit_scale = limited.scale;
    out.slew_limited = slewed.limited;
    out.limited = limited.limited || slewed.limited;
    return out;
}

CoilCurrents_A FieldCommander::zero() {
    return slew_.stop();
}

}  // namespace microsteer::coils
