#include "microsteer/vision/BlobDetector.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace microsteer::vision {

namespace {
constexpr std::size_t kFoundPerBandReserved = 256;
}  // namespace

BlobDetector::BlobDetector(DetectorSettings settings)
    : settings_(settings)
    , geometry_(DetectorGeometry::of(settings_))
    , bandpass_(settings_.refinement == Refinement::MaskedCentroid)
    , background_(settings_.background_scale_px)
    , bands_{RowBand(settings_, geometry_), RowBand(settings_, geometry_)}
    , centroid_(settings_, geometry_) {
    // Room for a crowded ROI or band from the start: a robot's window that meets one more
    // neighbour than ever before must not allocate on the loop thread.
    for (RowBand& band : bands_)
        band.found.reserve(kFoundPerBandReserved);
    merger_.reserve(2 * kFoundPerBandReserved);
}

void BlobDetector::setThreads(int threads) {
    threads_ = std::clamp(threads, 1, 2);
}

Result<void> BlobDetector::detect(const cv::Mat& image, std::vector<Detection>& out) {
    return run(image, cv::Rect(0, 0, image.cols, image.rows), out);
}

Result<void> BlobDetector::detectInRegion(const cv::Mat& image, cv::Rect roi_px,
                                          std::vector<Detection>& out) {
    return run(image, roi_px, out);
}

Result<void> BlobDetector::run(const cv::Mat& image, cv::Rect roi, std::vector<Detection>& out) {
    out.clear();
    for (RowBand& band : bands_) {
        band.peaks.clear();
        band.found.clear();
    }
    last_candidates_ = 0;
    last_bands_ = 1;
    plane_ = cv::Mat();  // lastCoverage() must not look at an earlier frame
    if (image.empty()) {
        return makeError(ErrorCategory::InvalidArgument,
                         "BlobDetector: the frame is empty; pass a decoded image");
    }
    const int depth = image.depth();
    const int channels = image.channels();
    if ((depth != CV_8U && depth != CV_16U && depth != CV_32F) ||
        (channels != 1 && channels != 3 && channels != 4) || image.dims != 2) {
        return makeError(ErrorCategory::InvalidArgument,
                         "BlobDetector: unsupported frame type " + cv::typeToString(image.type()) +
                             "; expected 8-bit, 16-bit or 32-bit float with 1 (grey), 3 (BGR) or "
                             "4 (BGRA) channels");
    }
    region_ = roi & cv::Rect(0, 0, image.cols, image.rows);
    if (region_.width < 3 || region_.height < 3)
        return {};

    plane_ = channels_.select(image, region_, settings_.channel);
    background_.estimate(plane_);
    decidePolarityAndThreshold();

    // Two bands split the map rows in halves; each reports its own rows' detections, so band 0's
    // followed by band 1's are the one band's list in its (raster) order.
    const int map_rows = plane_.rows / mapFactor();
    last_bands_ = bandsFor(map_rows);
    bands_[0].own_begin = 0;
    bands_[0].own_end = last_bands_ == 1 ? map_rows : map_rows / 2;
    bands_[1].own_begin = bands_[0].own_end;
    bands_[1].own_end = map_rows;
    if (last_bands_ == 2) {
        if (!worker_)
            worker_ = std::make_unique<BandWorker>();
        struct Job {
            BlobDetector* detector;
            RowBand* band;
        } job{this, &bands_[1]};
        worker_->start(&BlobDetector::searchBandJob, &job);
        searchBand(bands_[0]);
        worker_->wait();
    } else {
        searchBand(bands_[0]);
    }
    for (int b = 0; b < last_bands_; ++b) {
        const RowBand& band = bands_[static_cast<std::size_t>(b)];
        last_candidates_ += band.peaks.candidates().size();
        out.insert(out.end(), band.found.begin(), band.found.end());
    }
    merger_.merge(out, geometry_.separation_px);
    for (Detection& d : out) {
        d.position_px += PixelVec{static_cast<double>(region_.x), static_cast<double>(region_.y)};
    }
    return {};
}

void BlobDetector::decidePolarityAndThreshold() {
    last_polarity_ = settings_.polarity;
    if (last_polarity_ == Polarity::Auto) {
        last_polarity_ = background_.darkTailMoment() >= background_.brightTailMoment()
                             ? Polarity::Dark
                             : Polarity::Bright;
    }
    polarity_sign_ = last_polarity_ == Polarity::Dark ? -1.0 : 1.0;
    // In units of the data only (noise and quantisation step), never of the container's
    // full scale: 12-bit data in a 16-bit frame use a small part of that range.
    last_threshold_ =
        settings_.threshold
            ? *settings_.threshold
            : std::max(settings_.threshold_sigma * background_.noiseSigma(),
                       settings_.min_threshold_steps * background_.quantisationStep());
}

int BlobDetector::mapFactor() const {
    // The band pass is at full resolution; the smoothed signal is shrunk, but never below three
    // map pixels across.
    const int f =
        bandpass_ ? 1 : std::min(geometry_.downsample, std::min(plane_.cols, plane_.rows) / 3);
    return std::max(1, f);
}

int BlobDetector::bandsFor(int map_rows) const {
    // The band pass's refinement reads the map around a moving centre (no fixed overlap), and
    // float sums in another order are not the same bit for bit: those stay one band, as do
    // frames too small to repay the hand-over.
    const bool splittable = !bandpass_ && plane_.depth() != CV_32F;
    return threads_ == 2 && splittable && map_rows >= kMinMapRowsForTwoBands ? 2 : 1;
}

void BlobDetector::searchBandJob(void* context) {
    struct Job {
        BlobDetector* detector;
        RowBand* band;
    };
    const Job* job = static_cast<const Job*>(context);
    job->detector->searchBand(*job->band);
}

void BlobDetector::searchBand(RowBand& band) {
    const int fac = mapFactor();
    // The smoothed map of an object that just reaches the threshold everywhere is ≈ half of
    // it at the centre (disc area over box area, minus the halo); below that it is noise.
    const auto floor = static_cast<float>(0.3 * last_threshold_);
    const int radius =
        std::max(1, static_cast<int>(std::lround(0.5 * geometry_.separation_px / fac)));
    const float sign = static_cast<float>(polarity_sign_);
    const int map_rows = plane_.rows / fac;
    // The overlap: every own row's separation window lies inside the band's map.
    const int first = std::max(0, band.own_begin - radius);
    const int end = std::min(map_rows, band.own_end + radius);
    band.peaks.begin(plane_.cols / fac, end - first, floor, radius, band.own_begin - first,
                     band.own_end - first);
    if (bandpass_) {
        band_pass_.compute(plane_, geometry_.diameter_px, sign, band.map, band.peaks);
    } else {
        band.smoothed.compute(plane_, fac, geometry_.diameter_px, sign, background_, first, end,
                              band.map, band.peaks);
    }
    band.peaks.end(band.map);
    for (const Candidate& c : band.peaks.candidates()) {
        Detection d;
        const bool ok = bandpass_
                            ? centroid_.measure(band.map, last_threshold_, c, d)
                            : band.radial.measure(plane_, background_, sign, last_threshold_, c, d);
        if (ok)
            band.found.push_back(d);
    }
}

double BlobDetector::lastCoverage(PixelVec centre_px, double radius_px) const {
    if (plane_.empty())
        return 0.0;
    const double cx = centre_px.x - region_.x;
    const double cy = centre_px.y - region_.y;
    const int y_lo = std::max(0, static_cast<int>(std::floor(cy - radius_px)));
    const int y_hi = std::min(plane_.rows - 1, static_cast<int>(std::ceil(cy + radius_px)));
    const int x_lo = std::max(0, static_cast<int>(std::floor(cx - radius_px)));
    const int x_hi = std::min(plane_.cols - 1, static_cast<int>(std::ceil(cx + radius_px)));
    const double r2 = radius_px * radius_px;
    long inside = 0;
    long above = 0;
    for (int y = y_lo; y <= y_hi; ++y) {
        for (int x = x_lo; x <= x_hi; ++x) {
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r2)
                continue;
            ++inside;
            const double p = plane_.depth() == CV_8U    ? plane_.at<unsigned char>(y, x)
                             : plane_.depth() == CV_16U ? plane_.at<unsigned short>(y, x)
                                                        : plane_.at<float>(y, x);
            if (polarity_sign_ * (p - background_.at(x, y)) >= last_threshold_)
                ++above;
        }
    }
    return inside > 0 ? static_cast<double>(above) / static_cast<double>(inside) : 0.0;
}

}  // namespace microsteer::vision
