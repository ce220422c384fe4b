#pragma once
// A* on an occupancy grid around obstacles inflated by a clearance, then string pulling
// (line-of-sight shortcuts checked against the exact discs), i.e. a smooth-enough polyline
// for pure pursuit. Buffers are reserved once; planning reuses them.

#include <cstdint>
#include <span>
#include <vector>

#include "microsteer/core/Vec2.h"

namespace microsteer::control {

struct PlannerSettings {
    double cell_um{2.0};
    double border_um{30.0};
    // Largest grid; a bigger area makes the cells coarser instead.
    int max_cells{160 * 160};
};

class PathPlanner {
  public:
    explicit PathPlanner(PlannerSettings s = {});

    // Plans from start to goal around discs of radius clearance_um; writes the polyline
    // (start ... goal) into out. Returns false (and a straight line) when no path exists.
    bool plan(LabVec_um start_um, LabVec_um goal_um, std::span<const LabVec_um> obstacles_um,
              double clearance_um, std::vector<LabVec_um>& out);

    // Whether any disc of radius clearance_um intersects the path from node from_index on.
    static bool pathBlocked(std::span<const LabVec_um> path_um, std::size_t from_index,
                            std::span<const LabVec_um> obstacles_um, double clearance_um);
    static bool segmentFree(LabVec_um a, LabVec_um b, std::span<const LabVec_um> obstacles_um,
                            double clearance_um);

  private:
    struct Grid;  // the cells over the start/goal box (PathPlanner.cpp)

    bool planOnGrid(LabVec_um start_um, LabVec_um goal_um, std::span<const LabVec_um> obstacles_um,
                    double clearance_um, double border_um, std::vector<LabVec_um>& out);
    // The steps of planOnGrid, on the members below (sized once: no allocation per plan).
    void blockObstacles(const Grid& grid, std::span<const LabVec_um> obstacles_um,
                        double clearance_um);
    void freeEnds(const Grid& grid, LabVec_um start_um, LabVec_um goal_um, double clearance_um);
    bool searchCells(const Grid& grid, std::int32_t start_cell, std::int32_t goal_cell);
    void traceCells(const Grid& grid, LabVec_um start_um, LabVec_um goal_um,
                    std::int32_t start_cell, std::int32_t goal_cell);
    void pullString(std::span<const LabVec_um> obstacles_um, double sight_um,
                    std::vector<LabVec_um>& out) const;

    PlannerSettings s_;
    std::vector<std::uint8_t> blocked_;
    std::vector<float> g_;
    std::vector<std::int32_t> parent_;
    std::vector<std::uint8_t> closed_;
    struct OpenEntry {
        float f;
        std::int32_t cell;
    };
    std::vector<OpenEntry> open_;
    std::vector<LabVec_um> raw_;
};

}  // namespace microsteer::control
