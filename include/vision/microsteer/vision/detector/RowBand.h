#pragma once
// One row band of the detector's candidate search and measurement: the candidate map of its
// own map rows plus an overlap of the peak radius on either side (so every maximum in its own
// rows is compared with its whole separation window; the box filter reads the plane beyond
// the band itself), the peaks of its own rows only, a refiner with its own work buffers, and
// the detections it measured. The detector runs one band for the whole frame, or two at once
// (the second on its BandWorker): each works on its own members and reads the plane and the
// background, which nothing writes meanwhile.

#include <vector>

#include "microsteer/vision/Detection.h"
#include "microsteer/vision/DetectorSettings.h"
#include "microsteer/vision/detector/CandidateMap.h"
#include "microsteer/vision/detector/DetectorGeometry.h"
#include "microsteer/vision/detector/PeakFinder.h"
#include "microsteer/vision/detector/RadialSymmetryRefiner.h"
#include "microsteer/vision/detector/SmoothedSignal.h"

namespace microsteer::vision {

struct RowBand {
    RowBand(const DetectorSettings& settings, const DetectorGeometry& geometry)
        : radial(settings, geometry) {}

    SmoothedSignal smoothed;
    CandidateMap map;
    PeakFinder peaks;
    RadialSymmetryRefiner radial;
    std::vector<Detection> found;  // capacity kept between frames
    int own_begin{0};              // the map rows this band reports, [own_begin, own_end)
    int own_end{0};
};

}  // namespace microsteer::vision
