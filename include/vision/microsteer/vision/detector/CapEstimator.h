#pragma once
// The Janus cap's direction and how sure it is, measured on a bead once its centre is known
// (used by RadialSymmetryRefiner). The darker cap pulls the centroid of the flattened,
// polarity-corrected signal (v = max(0, signal) in a disc of the expected radius) towards
// itself, so centre − centroid points away from the cap, along the propulsion heading.
//
// Confidence: white pixel noise σ moves the centroid by σ·sqrt(Σ r²/2)/Σ v per axis (Σ r² over
// the pixels with signal); a symmetric bead's own asymmetry (a centre error, oblique light, a
// neighbour, a speck) adds `offset_floor` × radius. With z = |offset| / the root sum of the
// two, a symmetric bead shows an offset above z with probability exp(−z²/2) (Rayleigh), and
// the confidence is 1 − that.

#include <optional>

#include "microsteer/core/Vec2.h"

namespace microsteer::vision {

struct CapMeasurement {
    std::optional<Vec2> direction;  // unit, image axes, pointing away from the cap
    double confidence{0.0};         // 0 when there is no direction
    double offset_px{0.0};          // |centre − centroid|
};

struct CapEstimatorInput {
    const float* window;  // flattened, polarity-corrected signal, row-major
    int width_px;
    int height_px;
    double centre_x;  // window coordinates
    double centre_y;
    double diameter_px;          // the expected diameter of the bead
    double noise_sigma;          // the frame's pixel noise, signal units
    double min_offset_fraction;  // of the radius: below it no direction is reported
    double offset_floor;         // of the radius: a symmetric bead's own offset (rms per axis)
};

CapMeasurement measureCap(const CapEstimatorInput& in);

}  // namespace microsteer::vision
