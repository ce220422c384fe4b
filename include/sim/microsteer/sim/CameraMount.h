#pragma once
// How the simulated camera is mounted against the coil axes. The world lives in the coil frame
// (its field, positions and headings); a real camera sees that plane through its mount: turned
// about the optical axis and, behind an odd number of mirrors (beam splitters, a side port),
// mirrored. The microscope maps the world's ground truth through this mount before rendering,
// so the image, and the ground truth that travels with it, are in the camera's lab frame
// (ImageToLab), exactly what a tracker at such a microscope would see.
//
// The convention is CameraToCoilFrame's (coils_model): coil = Rz(rotation_deg) · Mirror · lab,
// Mirror = diag(1, -1) when mirrored, about the centre of the view. So the frame that undoes a
// mount is CameraToCoilFrame(rotation_deg, mirror) with the same two values.

#include "microsteer/core/Coils.h"
#include "microsteer/core/GroundTruth.h"
#include "microsteer/core/Vec2.h"

namespace microsteer::sim {

class CameraMount {
  public:
    CameraMount() = default;  // the camera's axes are the coil axes
    // `centre_um`: the point the camera turns about (the centre of the view), the same in
    // both frames.
    CameraMount(double rotation_deg, bool mirror, LabVec_um centre_um);

    bool identity() const { return identity_; }

    LabVec_um toCamera(LabVec_um world_um) const;
    LabVec_um toWorld(LabVec_um camera_um) const;
    // A direction (counter-clockwise from +x) in the world, as the camera sees it.
    double angleToCamera_rad(double world_rad) const;
    FieldVector_mT fieldToCamera(const FieldVector_mT& world_mT) const;
    // Positions, headings, moment offsets and the field into the camera's frame; `in_view`
    // is recomputed by the caller (it needs the image geometry).
    void toCamera(GroundTruth& truth) const;

  private:
    LabVec_um rotateToCamera(LabVec_um v) const;

    bool identity_{true};
    bool mirror_{false};
    double rotation_rad_{0.0};
    double cos_{1.0};
    double sin_{0.0};
    LabVec_um centre_um_{};
};

}  // namespace microsteer::sim
