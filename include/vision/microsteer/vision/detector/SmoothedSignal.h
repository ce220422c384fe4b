#pragma once
// Stage 3 of the detector, radial-symmetry path: the candidate map is the flattened signal on
// a plane shrunk by `factor` (area sums of factor × factor blocks), box-filtered over half a
// diameter (fills rings and halos, so each object has one maximum at its centre, and stays
// small enough to separate crowded neighbours). The block sums and the box are integer
// running sums of the raw pixels; the background is subtracted afterwards (a box passes the
// bilinear background unchanged, so the order does not matter). Float planes use the same
// running sums in double. Each finished row goes to the PeakFinder at once.
//
// One pass over the plane, in cache: the block rows live in a ring of the few rows the
// vertical box spans (a frame-sized buffer was written and read back), the block sums add
// whole plane rows first (contiguous, vectorised) and reduce them across once per block row,
// 8-bit planes use 16-bit sums wherever every sum fits (twice the vector lanes), a small
// horizontal box is a direct sum of shifted rows (vectorised; the running sum is a serial
// chain), and the background is interpolated per stretch between two tile centres (a
// per-pixel gather was a fifth of the detector's time). All integer, so the map is the same
// bit for bit as the straightforward order gives.

#include <opencv2/core/mat.hpp>

#include <vector>

#include "microsteer/vision/detector/BackgroundEstimator.h"
#include "microsteer/vision/detector/CandidateMap.h"
#include "microsteer/vision/detector/PeakFinder.h"

namespace microsteer::vision {

class SmoothedSignal {
  public:
    // The whole map. `plane` 8U, 16U or 32F; `sign` +1 for bright objects, −1 for dark ones.
    void compute(const cv::Mat& plane, int factor, double diameter_px, float sign,
                 const BackgroundEstimator& background, CandidateMap& map, PeakFinder& peaks);
    // Only map rows [first_row, end_row) of the whole plane's map, into `map` (its row 0 is
    // map row first_row, `map.first_row` says so): a row band, the same values bit for bit as
    // those rows of the whole map.
    void compute(const cv::Mat& plane, int factor, double diameter_px, float sign,
                 const BackgroundEstimator& background, int first_row, int end_row,
                 CandidateMap& map, PeakFinder& peaks);
    // The horizontal box's half-width in map pixels for these settings (how far a map value
    // reaches; the vertical one is the same).
    static int boxRadius(int factor, double diameter_px);

  private:
    template <class T, class Acc>
    void computeT(const cv::Mat& plane, int factor, double diameter_px, float sign,
                  const BackgroundEstimator& background, int first_row, int end_row,
                  CandidateMap& map, PeakFinder& peaks, std::vector<Acc>& sums);
    // Map columns between the same two tile centres share their end values.
    void prepareBackground(const BackgroundEstimator& background, int sw, int factor, int w);
    // The interpolated background of map row `sy`, one value per tile column (+1 repeated).
    const float* backgroundTileRow(const BackgroundEstimator& background, int sy, int factor,
                                   int h);

    // The ring of block rows, the plane rows' column sums, the vertical box (padded by the
    // horizontal radius) and the boxed row: parts of one buffer per accumulator type.
    std::vector<int> int_sums_;
    std::vector<unsigned short> narrow_sums_;
    std::vector<double> double_sums_;
    std::vector<float> bg_row_;
    std::vector<float> bg_ax_;
    // Per tile column t: the map columns [bg_seg_begin_[t], bg_seg_begin_[t + 1]) interpolate
    // between tile centres t and t + 1 (clamped at the last).
    std::vector<int> bg_seg_begin_;
};

}  // namespace microsteer::vision
