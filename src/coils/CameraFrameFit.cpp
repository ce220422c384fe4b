#include "microsteer/coils/CameraFrameFit.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "microsteer/core/Angles.h"

namespace microsteer::coils {

namespace {

struct Hypothesis {
    double rotation_rad{0.0};
    double residual_rms_rad{0.0};
};

// coil = rotation + sign * lab for every sample: the least-squares rotation on the circle is
// the circular mean of (coil - sign * lab); the residuals are wrapped around it.
Hypothesis fitHypothesis(std::span<const FrameSample> samples, double sign) {
    double sum_sin = 0.0;
    double sum_cos = 0.0;
    for (const FrameSample& s : samples) {
        const double r = s.field_heading_coil_rad - sign * s.motion_heading_lab_rad;
        sum_sin += std::sin(r);
        sum_cos += std::cos(r);
    }
    Hypothesis h;
    h.rotation_rad = std::atan2(sum_sin, sum_cos);
    double squares = 0.0;
    for (const FrameSample& s : samples) {
        const double r = s.field_heading_coil_rad - sign * s.motion_heading_lab_rad;
        const double e = wrapAngle_rad(r - h.rotation_rad);
        squares += e * e;
    }
    h.residual_rms_rad = std::sqrt(squares / static_cast<double>(samples.size()));
    return h;
}

// Twice the headings: the two hypotheses differ by a turn of 2*heading, so headings that all
// lie on one axis (2*heading the same) cannot tell them apart.
bool headingsSpread(std::span<const FrameSample> samples) {
    const double first = 2.0 * samples.front().field_heading_coil_rad;
    for (const FrameSample& s : samples) {
        if (std::abs(wrapAngle_rad(2.0 * s.field_heading_coil_rad - first)) > degToRad(20.0))
            return true;
    }
    return false;
}

}  // namespace

Result<CameraFrameFit> fitCameraToCoilFrame(std::span<const FrameSample> samples,
                                            const FrameFitLimits& limits) {
    if (samples.size() < 3)
        return makeError(ErrorCategory::InvalidArgument,
                         "the frame fit needs at least three field headings, got " +
                             std::to_string(samples.size()));
    for (const FrameSample& s : samples) {
        if (!std::isfinite(s.field_heading_coil_rad) || !std::isfinite(s.motion_heading_lab_rad))
            return makeError(ErrorCategory::InvalidArgument,
                             "the frame fit got a non-finite angle");
    }
    if (!headingsSpread(samples))
        return makeError(ErrorCategory::InvalidArgument,
                         "the field headings all lie on one axis: they cannot tell a mirror "
                         "from a rotation");
    const Hypothesis proper = fitHypothesis(samples, +1.0);
    const Hypothesis mirrored = fitHypothesis(samples, -1.0);
    const bool mirror = mirrored.residual_rms_rad < proper.residual_rms_rad;
    const Hypothesis& chosen = mirror ? mirrored : proper;
    const Hypothesis& other = mirror ? proper : mirrored;

    CameraFrameFit fit;
    fit.frame = CameraToCoilFrame(radToDeg(wrapAngle_rad(chosen.rotation_rad)), mirror);
    fit.samples = static_cast<int>(samples.size());
    fit.residual_rms_deg = radToDeg(chosen.residual_rms_rad);
    fit.other_residual_rms_deg = radToDeg(other.residual_rms_rad);
    fit.rotation_sigma_deg =
        fit.residual_rms_deg / std::sqrt(static_cast<double>(samples.size() - 1));
    const double margin_deg = fit.other_residual_rms_deg - fit.residual_rms_deg;
    fit.confident =
        fit.residual_rms_deg <= limits.max_residual_deg && margin_deg >= limits.min_margin_deg;
    std::ostringstream why;
    why.precision(3);
    if (fit.confident) {
        why << "confident: residual " << fit.residual_rms_deg << " deg, the other handedness "
            << fit.other_residual_rms_deg << " deg";
    } else if (fit.residual_rms_deg > limits.max_residual_deg) {
        why << "not confident: residual " << fit.residual_rms_deg << " deg is above "
            << limits.max_residual_deg
            << " deg (the robot did not follow the field steadily: a longer hold, a stronger "
               "field, or another robot)";
    } else {
        why << "not confident: the other handedness fits within " << margin_deg
            << " deg of this one (less than " << limits.min_margin_deg
            << " deg): use more headings round the circle";
    }
    fit.verdict = why.str();
    return fit;
}

}  // namespace microsteer::coils
