#pragma once
// The image the candidates are looked for in: the background-flattened signal smoothed over
// half a diameter at reduced resolution (radial-symmetry path) or the Crocker–Grier band pass
// at full resolution (masked-centroid path). Positive towards the objects' polarity. One map
// pixel covers factor × factor plane pixels. A row band of the map (the detector's two-band
// path) holds rows [first_row, first_row + rows) of the whole plane's map.

#include <cstddef>
#include <vector>

namespace microsteer::vision {

struct CandidateMap {
    std::vector<float> values;  // cols × rows, row-major; capacity kept between frames
    int cols{0};
    int rows{0};
    int factor{1};
    int first_row{0};  // the whole map's row that row 0 here is

    void resize(int map_cols, int map_rows, int map_factor) {
        cols = map_cols;
        rows = map_rows;
        factor = map_factor;
        first_row = 0;
        values.resize(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows));
    }
    float* row(int y) { return values.data() + static_cast<std::size_t>(y) * cols; }
    const float* row(int y) const { return values.data() + static_cast<std::size_t>(y) * cols; }
};

}  // namespace microsteer::vision
