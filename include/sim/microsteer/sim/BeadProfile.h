#pragma once
// The analytic bright-field look of one bead (a dark disc, a bright diffraction ring and an
// optional darker Janus cap), multiplied into a float image. Shared by the moving particles
// (BrightFieldRenderer) and the static ones drawn once (StaticScene), so a stuck bead looks
// exactly like a free one. docs/simulation.md "What a frame looks like" gives the formulas.

#include "microsteer/core/Vec2.h"

namespace microsteer::sim {

// A float image the profile is drawn into: row-major, `width_px` floats a row.
struct FloatImageView {
    float* data;
    int width_px;
    int height_px;
};

struct BeadLook {
    double radius_px{0.0};
    double edge_sigma_px{0.0};   // optical blur of the edge
    double contrast{1.0};        // 1 in focus, smaller out of focus
    double halo_offset_px{0.0};  // ring centre outside the edge (before the blur is added)
    double halo_width_px{0.0};   // ring 1-sigma half width (before the blur is added)
    double cap_contrast{0.0};    // 0: symmetric bead
    double cap_angle_rad{0.0};   // image angle (y down) from the centre towards the cap
};

// Optics of a bead `defocus_um` from the focal plane at `um_per_px`: the edge blur, the
// contrast and the ring as the renderer has always drawn them (no cap).
BeadLook beadLookAtDefocus(double radius_um, double defocus_um, double um_per_px);

// Multiplies the bead's transmission into `image` around `centre_px` (clipped to the image).
void multiplyBead(FloatImageView image, PixelVec centre_px, const BeadLook& look);

}  // namespace microsteer::sim
