#pragma once
// What the blob detector looks for. The defaults suit the simulated microscope: 4.7 µm Janus
// beads imaged at 0.345 µm/px (≈13.6 px across), a dark disc with a bright halo and a cap that
// is darker on one side, on a slowly varying bright background.

#include <optional>

namespace microsteer::vision {

// Dark = objects darker than the background (bright field), Bright = brighter (fluorescence),
// Auto = decided per call from which side of the background has the larger third moment of its
// strong deviations (BackgroundEstimator): right for dark beads with a bright halo and for bright
// beads with a dark ring alike.
enum class Polarity { Dark = 1, Bright, Auto };

// Which plane of a colour (BGR/BGRA) frame to use; ignored for grey frames.
enum class Channel { Gray = 1, Red, Green, Blue };

// How the sub-pixel centre is found inside each candidate's window.
enum class Refinement {
    // Radial-symmetry centre (Parthasarathy, Nat. Methods 2012): the point closest to all the
    // lines along the local intensity gradients. Unbiased for any radially symmetric profile,
    // rings included, and insensitive to the darker cap: the default for the robots.
    RadialSymmetry = 1,
    // Iterated centroid of the flattened signal in a circular mask centred on the current
    // estimate (the Crocker–Grier/trackpy estimator): best for small crowded particles.
    MaskedCentroid,
};

struct DetectorSettings {
    Polarity polarity{Polarity::Dark};
    Channel channel{Channel::Gray};
    Refinement refinement{Refinement::RadialSymmetry};

    // Calibration; the µm figures below are converted with ImageToLab.
    double um_per_px{0.345};
    // Expected object diameter. diameter_px, when set, wins over diameter_um.
    double diameter_um{4.7};
    std::optional<double> diameter_px;
    // Accepted range of the measured diameter (2·sqrt(area/π)); unset = 0.4× and 2× the
    // expected diameter (1.9–9.4 µm for the default bead).
    std::optional<double> min_diameter_um;
    std::optional<double> max_diameter_um;
    // Objects more elongated than this are rejected (0 = round, 1 = a line; see Detection).
    double max_eccentricity{0.6};
    // Minimum separation between two detections; unset = the expected diameter.
    std::optional<double> min_separation_px;

    // Background flattening: the background is the median of tiles of this size, interpolated
    // between tile centres. Must be several diameters so that objects do not pull it.
    double background_scale_px{128.0};

    // Threshold on the flattened signal (input intensity units, positive = towards the
    // object's polarity). Unset = automatic: threshold_sigma × the robust noise (MAD), and
    // never below min_threshold_steps quantisation steps of the data (one grey level for 8-bit
    // or right-aligned 10–16-bit data, 16 counts for 12-bit data shifted into 16 bits), so a
    // noiseless frame does not turn every quantisation step into an object. Both scale with
    // the data: the same frame at any bit depth, offset or gain gets the same detections.
    std::optional<double> threshold;
    double threshold_sigma{5.0};
    double min_threshold_steps{5.0};
    // Reject candidates whose integrated signal (Detection::mass) is below this.
    double min_mass{0.0};

    // Candidates are searched on an image shrunk by this integer factor (area averaging) and
    // measured at full resolution; 0 = automatic (≈ diameter / 5, at least 1).
    int downsample{0};

    // Radial symmetry uses the gradients between these fractions of the diameter from the
    // centre. The default annulus is the whole bead and its halo; for ring-shaped beads whose
    // bright centre is off-axis (defocus), excluding the centre (inner ≈ 0.4) follows the ring.
    double radial_inner_fraction{0.0};
    double radial_outer_fraction{0.75};

    // Cap direction is reported when the centroid–centre offset exceeds this fraction of the
    // radius (below it the estimate is noise).
    double min_cap_offset_fraction{0.02};
    // A symmetric bead's own centroid–centre offset (rms per axis, fraction of the radius: a
    // centre error, oblique light, a neighbour), which the cap confidence must not take for a
    // cap (detector/CapEstimator.h; measured in docs/tracking.md "Cap direction").
    double cap_offset_floor{0.06};
};

}  // namespace microsteer::vision
