#pragma once
// Stage 6 of the detector (Refinement::RadialSymmetry): measures one candidate at full
// resolution. A window of the flattened signal (±0.75 diameter + 1 around the candidate), the
// connected region above threshold (size filter), the radial-symmetry centre (Parthasarathy,
// Nat. Methods 2012) from Roberts-cross gradients smoothed 3×3, iterated three times on an
// annulus around the estimate, then trackpy's moments in a disc of the expected diameter
// (mass, radius of gyration, eccentricity) and the cap (CapEstimator).

#include <opencv2/core/mat.hpp>

#include <vector>

#include "microsteer/vision/Detection.h"
#include "microsteer/vision/DetectorSettings.h"
#include "microsteer/vision/detector/BackgroundEstimator.h"
#include "microsteer/vision/detector/ConnectedRegion.h"
#include "microsteer/vision/detector/DetectorGeometry.h"
#include "microsteer/vision/detector/PeakFinder.h"

namespace microsteer::vision {

class RadialSymmetryRefiner {
  public:
    RadialSymmetryRefiner(const DetectorSettings& settings, const DetectorGeometry& geometry);

    // `plane` 8U, 16U or 32F; `sign` +1 for bright objects, −1 for dark ones; `threshold` on the
    // flattened signal. False when the candidate is rejected (size, shape, mass, no centre);
    // `d` is in plane pixels.
    bool measure(const cv::Mat& plane, const BackgroundEstimator& background, float sign,
                 double threshold, const Candidate& c, Detection& d);

  private:
    template <class T>
    bool measureT(const cv::Mat& plane, const BackgroundEstimator& background, float sign,
                  double threshold, const Candidate& c, Detection& d);
    void smoothedGradients(int ww, int wh);
    // The radial-symmetry centre starting from (ex, ey), window coordinates.
    void fitCentre(int ww, int wh, double& ex, double& ey) const;
    bool moments(int ww, int wh, double ex, double ey, double area, int win_x, int win_y,
                 double noise_sigma, Detection& d) const;

    double diameter_px_;
    double min_diameter_px_;
    double max_diameter_px_;
    double inner_fraction_;
    double outer_fraction_;
    double min_mass_;
    double max_eccentricity_;
    double min_cap_offset_fraction_;
    double cap_offset_floor_;
    ConnectedRegion region_;
    std::vector<float> window_;
    std::vector<float> grad_x_;
    std::vector<float> grad_y_;
    std::vector<float> row_sum_x_;
    std::vector<float> row_sum_y_;
};

}  // namespace microsteer::vision
