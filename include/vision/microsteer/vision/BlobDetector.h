#pragma once
// Finds every robot-like blob in a frame (see docs/tracking.md). It composes the stages in
// vision/detector/, in this order:
//   ChannelSelector      the plane to work on (grey, or one channel of a colour frame)
//   BackgroundEstimator  tile medians (the background) and the robust noise
//   (polarity and threshold, decided here from the two above and the settings)
//   SmoothedSignal or BandPass, the candidate map, feeding the PeakFinder row by row
//   RadialSymmetryRefiner or MaskedCentroidRefiner, each candidate measured at full
//                        resolution (ConnectedRegion for its size)
//   DuplicateMerger      one detection per object
//
// With setThreads(2), a large enough integer frame on the radial-symmetry path is split into
// two row bands (detector/RowBand.h) searched and measured at once, the second on a persistent
// worker thread; the detections are the same, in the same order, as one band gives.
//
// Work buffers are members of the stages whose capacity is kept: once warmed up on the largest
// frame (or ROI) it will see, detect() and detectInRegion() allocate nothing, and `out` keeps
// its capacity. No OpenCV processing function is called (they allocate internally); the
// filters are integer running sums written here.

#include <opencv2/core/mat.hpp>

#include <array>
#include <memory>
#include <vector>

#include "microsteer/core/Result.h"
#include "microsteer/core/Vec2.h"
#include "microsteer/vision/Detection.h"
#include "microsteer/vision/DetectorSettings.h"
#include "microsteer/vision/detector/BackgroundEstimator.h"
#include "microsteer/vision/detector/BandPass.h"
#include "microsteer/vision/detector/BandWorker.h"
#include "microsteer/vision/detector/ChannelSelector.h"
#include "microsteer/vision/detector/DetectorGeometry.h"
#include "microsteer/vision/detector/DuplicateMerger.h"
#include "microsteer/vision/detector/MaskedCentroidRefiner.h"
#include "microsteer/vision/detector/RowBand.h"

namespace microsteer::vision {

class BlobDetector {
  public:
    explicit BlobDetector(DetectorSettings settings);

    // 8-bit, 16-bit (any bit depth in it, any part of its range) or 32-bit float, with 1,
    // 3 (BGR) or 4 (BGRA) channels; anything else is an InvalidArgument Error naming the
    // type. `out` is cleared first.
    Result<void> detect(const cv::Mat& image, std::vector<Detection>& out);
    // Only inside roi_px (clipped to the image; an ROI at the border works). Positions are in
    // full-image pixels. The cost depends on the ROI, not on the frame size.
    Result<void> detectInRegion(const cv::Mat& image, cv::Rect roi_px, std::vector<Detection>& out);

    // 1 (default): everything on the calling thread. 2: frames of at least
    // kMinMapRowsForTwoBands map rows (8/16-bit, radial symmetry) are split into two row bands,
    // the second searched on a worker thread started at the first such frame and kept.
    void setThreads(int threads);
    int threads() const { return threads_; }
    static constexpr int kMinMapRowsForTwoBands = 256;

    const DetectorSettings& settings() const { return settings_; }
    double diameter_px() const { return geometry_.diameter_px; }
    // The threshold actually used by the last call (flattened-signal units).
    double lastThreshold() const { return last_threshold_; }
    // The polarity the last call used (resolves Auto).
    Polarity lastPolarity() const { return last_polarity_; }
    // The last call's background statistics: noise, quantisation step, tail energies.
    const BackgroundEstimator& lastBackground() const { return background_; }
    // Candidates (local maxima) the last call measured, before the filters.
    std::size_t lastCandidateCount() const { return last_candidates_; }
    // How many row bands the last call used (1 or 2).
    int lastBands() const { return last_bands_; }
    // Fraction of the pixels within radius_px of centre_px (image pixels) whose flattened
    // signal was above the threshold in the last call's region (0 where the region is not):
    // tells "something covers this place" from "nothing is there".
    double lastCoverage(PixelVec centre_px, double radius_px) const;

  private:
    Result<void> run(const cv::Mat& image, cv::Rect roi, std::vector<Detection>& out);
    void decidePolarityAndThreshold();
    int mapFactor() const;
    int bandsFor(int map_rows) const;
    // Candidates of the band's own rows, then each measured into band.found.
    void searchBand(RowBand& band);
    static void searchBandJob(void* context);

    DetectorSettings settings_;
    DetectorGeometry geometry_;
    bool bandpass_;

    ChannelSelector channels_;
    BackgroundEstimator background_;
    BandPass band_pass_;
    std::array<RowBand, 2> bands_;  // [0] is the whole frame when one band is used
    MaskedCentroidRefiner centroid_;
    DuplicateMerger merger_;
    int threads_{1};
    std::unique_ptr<BandWorker> worker_;  // made at the first two-band frame

    // Per-call state.
    cv::Mat plane_;    // the selected channel of the region, 8U/16U/32F: a view, never a copy
    cv::Rect region_;  // the region in image coordinates
    double polarity_sign_{-1.0};
    double last_threshold_{0.0};
    std::size_t last_candidates_{0};
    int last_bands_{1};
    Polarity last_polarity_{Polarity::Dark};
};

}  // namespace microsteer::vision
