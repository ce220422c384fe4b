#include "microsteer/sim/CameraMount.h"

#include <cmath>
#include <stdexcept>

#include "microsteer/core/Angles.h"

namespace microsteer::sim {

CameraMount::CameraMount(double rotation_deg, bool mirror, LabVec_um centre_um)
    : identity_(rotation_deg == 0.0 && !mirror)
    , mirror_(mirror)
    , rotation_rad_(degToRad(rotation_deg))
    , cos_(std::cos(rotation_rad_))
    , sin_(std::sin(rotation_rad_))
    , centre_um_(centre_um) {
    if (!std::isfinite(rotation_deg))
        throw std::invalid_argument("camera mount: the rotation must be a finite angle");
}

// camera = Mirror · Rz(-rotation) · world (the inverse of coil = Rz(rotation) · Mirror · lab).
LabVec_um CameraMount::rotateToCamera(LabVec_um v) const {
    const double x = cos_ * v.x + sin_ * v.y;
    const double y = -sin_ * v.x + cos_ * v.y;
    return LabVec_um{x, mirror_ ? -y : y};
}

LabVec_um CameraMount::toCamera(LabVec_um world_um) const {
    if (identity_)
        return world_um;
    return centre_um_ + rotateToCamera(world_um - centre_um_);
}

LabVec_um CameraMount::toWorld(LabVec_um camera_um) const {
    if (identity_)
        return camera_um;
    LabVec_um v = camera_um - centre_um_;
    if (mirror_)
        v.y = -v.y;
    return centre_um_ + LabVec_um{cos_ * v.x - sin_ * v.y, sin_ * v.x + cos_ * v.y};
}

double CameraMount::angleToCamera_rad(double world_rad) const {
    const double turned = world_rad - rotation_rad_;
    return wrapAngle_rad(mirror_ ? -turned : turned);
}

FieldVector_mT CameraMount::fieldToCamera(const FieldVector_mT& world_mT) const {
    const LabVec_um in_plane = rotateToCamera(LabVec_um{world_mT.x, world_mT.y});
    return FieldVector_mT{in_plane.x, in_plane.y, world_mT.z};
}

void CameraMount::toCamera(GroundTruth& truth) const {
    if (identity_)
        return;
    truth.field_mT = fieldToCamera(truth.field_mT);
    for (ParticleTruth& p : truth.particles) {
        p.position_um = toCamera(p.position_um);
        p.heading_rad = angleToCamera_rad(p.heading_rad);
        // A difference of two angles: a rotation leaves it, a mirror reverses its sense.
        if (mirror_)
            p.moment_offset_rad = wrapAngle_rad(-p.moment_offset_rad);
    }
}

}  // namespace microsteer::sim
