#pragma once
// Stage 4 of the detector: the candidates, i.e. the local maxima of the candidate map over the
// minimum separation that are above a floor. It works row by row while the map is produced:
// each finished row is flagged at once (above the floor and not below either horizontal
// neighbour; four columns at a time as a bit mask), while it is in the cache; only those few
// pixels (≈ 2 % of the frame on bulk_water) are kept, and each is confirmed against its vertical
// neighbours and then its whole separation window as soon as the rows below it within the
// separation exist.

#include <vector>

#include "microsteer/vision/detector/CandidateMap.h"

namespace microsteer::vision {

// A local maximum of the candidate map, in plane pixels (the centre of its map pixel; a row
// band's map says which whole-map row its first row is).
struct Candidate {
    int x_px;
    int y_px;
    float score;  // the map value there
};

class PeakFinder {
  public:
    // Before a map of cols × rows is produced. `floor` is in map units, `radius` in map
    // pixels; both bounds of the buffers are reserved here, so they never grow in steady state.
    // Only maxima in map rows [keep_begin, keep_end) become candidates (a row band keeps its
    // own rows; the rows of its overlap are there to be compared with); by default all.
    void begin(int cols, int rows, float floor, int radius, int keep_begin = 0,
               int keep_end = 1 << 30);
    // Row y of the map is complete.
    void rowDone(const CandidateMap& map, int y) {
        flagRow(map, y);
        confirm(map, y - radius_);
    }
    // The whole map is complete: the last rows are confirmed.
    void end(const CandidateMap& map) { confirm(map, map.rows - 1); }

    void clear() { candidates_.clear(); }
    const std::vector<Candidate>& candidates() const { return candidates_; }

  private:
    struct Pixel {
        int x;
        int y;
    };
    void flagRow(const CandidateMap& map, int y);
    void confirm(const CandidateMap& map, int last_row);

    float floor_{0.0f};
    int radius_{1};
    int keep_begin_{0};
    int keep_end_{0};
    std::vector<Pixel> pending_;  // flagged map pixels not yet confirmed, in raster order
    std::vector<Candidate> candidates_;
};

}  // namespace microsteer::vision
