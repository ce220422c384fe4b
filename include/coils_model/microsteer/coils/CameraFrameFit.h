#pragma once
// The camera-to-coil frame from observed motion: for a few field headings (in coil axes), the
// direction the robot moved in the image (lab frame). Two hypotheses, fitted each by least
// squares on angles: a proper rotation (coil = lab + rotation) and a reflection
// (coil = rotation - lab, i.e. mirror then rotate); the one with the smaller residual wins.
//
// The robot swims at an unknown, constant angle to its moment (the offset alpha): its motion
// is the field's heading minus alpha. That is a constant rotation too, and no measurement of
// motion alone can tell it from the camera's: the fitted rotation is the camera's rotation
// plus alpha, which is exactly the frame in which a field heading makes the robot move that
// way in the image. The controller's offset estimator then corrects whatever remains (alpha
// drifting, another robot). The mirror is what no estimator can absorb, and it is not
// ambiguous: a reflection reverses the sense in which the motion turns with the field.

#include <span>
#include <string>

#include "microsteer/coils/CameraToCoilFrame.h"
#include "microsteer/core/Result.h"

namespace microsteer::coils {

struct FrameSample {
    double field_heading_coil_rad{0.0};  // the in-plane field's direction, coil axes
    double motion_heading_lab_rad{0.0};  // the robot's velocity direction, lab (image) axes
};

struct FrameFitLimits {
    // The chosen hypothesis fits within this (RMS of the angle residuals): Brownian motion
    // and tracking noise spread single headings by a few degrees.
    double max_residual_deg{12.0};
    // The other hypothesis fits worse by at least this: with headings spread round the circle
    // the wrong handedness leaves residuals of tens of degrees.
    double min_margin_deg{25.0};
};

struct CameraFrameFit {
    CameraToCoilFrame frame;  // rotation_deg in (-180, 180]; mirrored or not
    int samples{0};
    double residual_rms_deg{0.0};        // of the chosen hypothesis
    double other_residual_rms_deg{0.0};  // of the other handedness
    double rotation_sigma_deg{0.0};      // standard error of the rotation (residual / sqrt(n-1))
    bool confident{false};               // within the limits
    std::string verdict;                 // one line for people: why (not) confident
};

// Needs at least three samples with headings that tell the two hypotheses apart (not all on
// one axis); otherwise, or for a non-finite angle, an InvalidArgument error.
Result<CameraFrameFit> fitCameraToCoilFrame(std::span<const FrameSample> samples,
                                            const FrameFitLimits& limits = {});

}  // namespace microsteer::coils
