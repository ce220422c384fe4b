#pragma once
// Finds every robot-like blob in a frame: channel selection, background flattening, automatic
// or manual threshold, candidates at reduced resolution, connected region, size/shape filters
// and a symmetric sub-pixel refinement at full resolution (see docs/tracking.md).
//
// Work buffers are members: after the first call on a given frame (or ROI) size, detect() and
// detectInRegion() allocate nothing, and `out` keeps its capacity.

#include <opencv2/core/mat.hpp>

#include <vector>

#include "microsteer/core/Result.h"
#include "microsteer/vision/Detection.h"
#include "microsteer/vision/DetectorSettings.h"

namespace microsteer::vision {

class BlobDetector {
  public:
    explicit BlobDetector(DetectorSettings settings);

    // 8- or 16-bit, 1, 3 (BGR) or 4 (BGRA) channels; anything else is an InvalidArgument
    // Error naming the type. `out` is cleared first.
    Result<void> detect(const cv::Mat& image, std::vector<Detection>& out);
    // Only inside roi_px (clipped to the image; an ROI at the border works). Positions are in
    // full-image pixels. The cost depends on the ROI, not on the frame size.
    Result<void> detectInRegion(const cv::Mat& image, cv::Rect roi_px, std::vector<Detection>& out);

    const DetectorSettings& settings() const { return settings_; }
    double diameter_px() const { return diameter_px_; }
    // The threshold actually used by the last call (flattened-signal units).
    double lastThreshold() const { return last_threshold_; }
    // The polarity the last call used (resolves Auto).
    Polarity lastPolarity() const { return last_polarity_; }
    // Candidates (local maxima) the last call measured, before the filters.
    std::size_t lastCandidateCount() const { return candidates_.size(); }

  private:
    struct Candidate {
        int x_px;
        int y_px;
        float score;
    };

    Result<void> run(const cv::Mat& image, cv::Rect roi, std::vector<Detection>& out);
    Result<void> selectChannel(const cv::Mat& image, cv::Rect roi);
    void estimateBackground();
    void findCandidates();
    bool measure(const Candidate& c, Detection& d);
    double backgroundAt(double x_px, double y_px) const;

    DetectorSettings settings_;
    double diameter_px_;
    double min_diameter_px_;
    double max_diameter_px_;
    double separation_px_;
    int factor_;
    bool bandpass_;

    // Per-call state (members so that steady-state calls do not allocate).
    cv::Mat plane_;       // the selected channel of the region, 8U or 16U
    cv::Mat plane_f_;     // plane_ as float, full resolution of the region
    cv::Mat small_;       // area-averaged, float
    cv::Mat background_;  // per-tile medians, float
    cv::Mat background_small_;
    cv::Mat signal_small_;
    cv::Mat smooth_small_;
    cv::Mat dilated_small_;
    cv::Mat dilate_kernel_;
    std::vector<float> samples_;
    std::vector<Candidate> candidates_;
    std::vector<int> stack_;
    std::vector<unsigned char> visited_;
    std::vector<float> window_;
    std::vector<float> grad_x_;
    std::vector<float> grad_y_;
    std::vector<float> smooth_x_;
    std::vector<float> smooth_y_;
    cv::Rect region_;  // region_ in image coordinates
    double polarity_sign_{-1.0};
    double full_scale_{255.0};
    double noise_{0.0};
    double last_threshold_{0.0};
    Polarity last_polarity_{Polarity::Dark};
    int tile_px_small_{1};
};

}  // namespace microsteer::vision
