#pragma once
// Stage 7 of the detector: two refined detections closer than half the separation are one
// object seen twice (a plateau or a ring with several maxima); the one with more mass is kept.
// A sweep in y order compares only the neighbours within that distance (all pairs took
// 0.2 ms on 680 particles).

#include <vector>

#include "microsteer/vision/Detection.h"

namespace microsteer::vision {

class DuplicateMerger {
  public:
    // Removes duplicates from `detections` in place; the survivors keep their order.
    void merge(std::vector<Detection>& detections, double separation_px);
    // Room for this many detections before the first merge (merge() grows with its input).
    void reserve(std::size_t detections) {
        order_.reserve(detections);
        removed_.reserve(detections);
    }

  private:
    std::vector<int> order_;
    std::vector<unsigned char> removed_;
};

}  // namespace microsteer::vision
