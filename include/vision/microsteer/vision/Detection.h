#pragma once
// One blob found by the BlobDetector.

#include <optional>

#include "microsteer/core/Vec2.h"

namespace microsteer::vision {

struct Detection {
    // Sub-pixel centre; origin at the centre of pixel (0,0), x = column, y = row.
    PixelVec position_px{};
    // Pixels of the connected region above threshold (full resolution).
    double area_px{0.0};
    // Integrated flattened signal inside a disc of the expected diameter around the centre
    // (trackpy's "mass", in input intensity units, polarity corrected so it is positive).
    double mass{0.0};
    // Radius of gyration of that signal about the centre, px (trackpy's "size").
    double size_px{0.0};
    // |Σ s·e^{2iθ}| / Σ s over the same disc: 0 for a round blob (trackpy's "ecc").
    double eccentricity{0.0};
    // Unit vector (image axes, y down) from the intensity-weighted centroid to the geometric
    // centre: points away from the darker cap. Unset when the offset is too small to trust.
    std::optional<Vec2> cap_direction;
    // 1 − the probability that pixel noise alone made an offset this large (0 when there is
    // no cap_direction): above 0.99 the cap direction is a measurement, not noise.
    double cap_confidence{0.0};
};

}  // namespace microsteer::vision
