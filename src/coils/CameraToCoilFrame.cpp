#include "microsteer/coils/CameraToCoilFrame.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "microsteer/core/Angles.h"

namespace microsteer::coils {

CameraToCoilFrame::CameraToCoilFrame(double rotation_deg, bool mirror)
    : rotation_deg_(rotation_deg), mirror_(mirror) {
    if (!std::isfinite(rotation_deg))
        throw std::invalid_argument("camera-to-coil rotation must be a finite angle in degrees");
    const double a = degToRad(rotation_deg);
    cos_ = std::cos(a);
    sin_ = std::sin(a);
}

Result<CameraToCoilFrame> CameraToCoilFrame::fromJson(const std::string& text,
                                                      const std::string& source) {
    const auto fail = [&](const std::string& what) {
        return makeError(ErrorCategory::InvalidArgument, source + ": " + what);
    };
    const nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded())
        return fail("not valid JSON");
    if (!doc.is_object())
        return fail("expected a JSON object at the top level");
    double rotation_deg = 0.0;
    bool mirror = false;
    for (const auto& [key, value] : doc.items()) {
        if (key == "rotation_deg") {
            if (!value.is_number())
                return fail("key \"rotation_deg\" must be a number (degrees)");
            rotation_deg = value.get<double>();
        } else if (key == "mirror") {
            if (!value.is_boolean())
                return fail("key \"mirror\" must be true or false");
            mirror = value.get<bool>();
        } else {
            return fail("unknown key \"" + key + "\" (known: rotation_deg, mirror)");
        }
    }
    return CameraToCoilFrame(rotation_deg, mirror);
}

std::string CameraToCoilFrame::toJson() const {
    nlohmann::ordered_json doc;
    doc["rotation_deg"] = rotation_deg_;
    doc["mirror"] = mirror_;
    return doc.dump(2) + "\n";
}

FieldVector_mT CameraToCoilFrame::toCoil(const FieldVector_mT& lab) const {
    const double y = mirror_ ? -lab.y : lab.y;
    return FieldVector_mT{cos_ * lab.x - sin_ * y, sin_ * lab.x + cos_ * y, lab.z};
}

FieldVector_mT CameraToCoilFrame::toLab(const FieldVector_mT& coil) const {
    // Inverse rotation, then the mirror (its own inverse).
    const double x = cos_ * coil.x + sin_ * coil.y;
    const double y = -sin_ * coil.x + cos_ * coil.y;
    return FieldVector_mT{x, mirror_ ? -y : y, coil.z};
}

}  // namespace microsteer::coils
