#include "microsteer/control/PathPlanner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "microsteer/control/PathTools.h"

namespace microsteer::control {
namespace {

constexpr float kSqrt2 = 1.41421356f;

}  // namespace

PathPlanner::PathPlanner(PlannerSettings s) : s_(s) {
    const auto n = static_cast<std::size_t>(std::max(1, s_.max_cells));
    blocked_.reserve(n);
    g_.reserve(n);
    parent_.reserve(n);
    closed_.reserve(n);
    open_.reserve(n * 2);
    raw_.reserve(n);
}

bool PathPlanner::segmentFree(LabVec_um a, LabVec_um b, std::span<const LabVec_um> obstacles,
                              double clearance_um) {
    for (const LabVec_um& o : obstacles) {
        if (distanceToSegment_um(a, b, o) < clearance_um) {
            return false;
        }
    }
    return true;
}

bool PathPlanner::pathBlocked(std::span<const LabVec_um> path, std::size_t from_index,
                              std::span<const LabVec_um> obstacles, double clearance_um) {
    for (std::size_t i = from_index + 1; i < path.size(); ++i) {
        if (!segmentFree(path[i - 1], path[i], obstacles, clearance_um)) {
            return true;
        }
    }
    return false;
}

bool PathPlanner::plan(LabVec_um start, LabVec_um goal, std::span<const LabVec_um> obstacles,
                       double clearance_um, std::vector<LabVec_um>& out) {
    out.clear();
    if (segmentFree(start, goal, obstacles, clearance_um)) {
        out.push_back(start);
        out.push_back(goal);
        return true;
    }
    // A wall longer than the border blocks every way round inside the grid: widen it
    // (the cells grow with it, the cell count stays bounded).
    for (double border = s_.border_um; border <= 4.0 * s_.border_um + 1e-9; border *= 2.0) {
        if (planOnGrid(start, goal, obstacles, clearance_um, border, out)) {
            return true;
        }
    }
    out.clear();
    out.push_back(start);
    out.push_back(goal);
    return false;
}

// Cells over the start/goal box with a border; coarser cells if the area is large.
struct PathPlanner::Grid {
    // `pad` around the box; cells of `cell_um`, or larger to stay within `max_cells`.
    static Grid over(LabVec_um start, LabVec_um goal, double pad, double cell_um, int max_cells);

    double x0;
    double y0;
    double w;
    double h;
    double cell;
    int nx;
    int ny;

    std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
    LabVec_um centre(int cx, int cy) const {
        return LabVec_um{x0 + (cx + 0.5) * cell, y0 + (cy + 0.5) * cell};
    }
    void cellOf(LabVec_um p, int& cx, int& cy) const {
        cx = std::clamp(static_cast<int>((p.x - x0) / cell), 0, nx - 1);
        cy = std::clamp(static_cast<int>((p.y - y0) / cell), 0, ny - 1);
    }
    std::int32_t indexOf(LabVec_um p) const {
        int cx = 0;
        int cy = 0;
        cellOf(p, cx, cy);
        return static_cast<std::int32_t>(cy * nx + cx);
    }
};

PathPlanner::Grid PathPlanner::Grid::over(LabVec_um start, LabVec_um goal, double pad,
                                          double cell_um, int max_cells) {
    Grid grid{};
    grid.x0 = std::min(start.x, goal.x) - pad;
    grid.y0 = std::min(start.y, goal.y) - pad;
    grid.w = std::abs(start.x - goal.x) + 2.0 * pad;
    grid.h = std::abs(start.y - goal.y) + 2.0 * pad;
    grid.cell = std::max(cell_um, 1e-3);
    if ((grid.w / grid.cell + 1.0) * (grid.h / grid.cell + 1.0) > static_cast<double>(max_cells)) {
        grid.cell = std::sqrt(grid.w * grid.h / static_cast<double>(max_cells)) * 1.05 + 1e-6;
    }
    grid.nx = std::max(2, static_cast<int>(std::ceil(grid.w / grid.cell)));
    grid.ny = std::max(2, static_cast<int>(std::ceil(grid.h / grid.cell)));
    return grid;
}

bool PathPlanner::planOnGrid(LabVec_um start, LabVec_um goal, std::span<const LabVec_um> obstacles,
                             double clearance_um, double border_um, std::vector<LabVec_um>& out) {
    out.clear();
    const Grid grid = Grid::over(start, goal, border_um + clearance_um, s_.cell_um, s_.max_cells);
    if (grid.size() > blocked_.capacity()) {
        return false;
    }
    blockObstacles(grid, obstacles, clearance_um);
    freeEnds(grid, start, goal, clearance_um);
    const std::int32_t start_cell = grid.indexOf(start);
    const std::int32_t goal_cell = grid.indexOf(goal);
    if (!searchCells(grid, start_cell, goal_cell)) {
        return false;
    }
    traceCells(grid, start, goal, start_cell, goal_cell);
    // The clearance is relaxed by half a cell, the grid's own resolution.
    pullString(obstacles, std::max(0.0, clearance_um - 0.5 * grid.cell), out);
    return true;
}

void PathPlanner::blockObstacles(const Grid& grid, std::span<const LabVec_um> obstacles,
                                 double clearance_um) {
    const int nx = grid.nx;
    const int ny = grid.ny;
    blocked_.assign(grid.size(), 0);
    for (const LabVec_um& o : obstacles) {
        const int r = static_cast<int>(std::ceil(clearance_um / grid.cell)) + 1;
        int ox = 0;
        int oy = 0;
        if (o.x < grid.x0 - clearance_um || o.x > grid.x0 + grid.w + clearance_um ||
            o.y < grid.y0 - clearance_um || o.y > grid.y0 + grid.h + clearance_um) {
            continue;
        }
        grid.cellOf(o, ox, oy);
        for (int cy = std::max(0, oy - r); cy <= std::min(ny - 1, oy + r); ++cy) {
            for (int cx = std::max(0, ox - r); cx <= std::min(nx - 1, ox + r); ++cx) {
                if ((grid.centre(cx, cy) - o).norm() < clearance_um) {
                    blocked_[static_cast<std::size_t>(cy) * nx + cx] = 1;
                }
            }
        }
    }
}

// A robot (or target) already inside an inflated obstacle must be able to leave it: free the
// disc of the clearance around both ends.
void PathPlanner::freeEnds(const Grid& grid, LabVec_um start, LabVec_um goal, double clearance_um) {
    const int nx = grid.nx;
    const int ny = grid.ny;
    for (const LabVec_um& end : {start, goal}) {
        const int r = static_cast<int>(std::ceil(clearance_um / grid.cell)) + 1;
        int ex = 0;
        int ey = 0;
        grid.cellOf(end, ex, ey);
        for (int cy = std::max(0, ey - r); cy <= std::min(ny - 1, ey + r); ++cy) {
            for (int cx = std::max(0, ex - r); cx <= std::min(nx - 1, ex + r); ++cx) {
                if ((grid.centre(cx, cy) - end).norm() <= clearance_um) {
                    blocked_[static_cast<std::size_t>(cy) * nx + cx] = 0;
                }
            }
        }
    }
}

// A* over the free cells, 8-connected, with the octile distance as heuristic. Fills parent_.
bool PathPlanner::searchCells(const Grid& grid, std::int32_t start_cell, std::int32_t goal_cell) {
    const int nx = grid.nx;
    const int ny = grid.ny;
    const int gx = goal_cell % nx;
    const int gy = goal_cell / nx;
    const std::size_t n = grid.size();
    g_.assign(n, std::numeric_limits<float>::infinity());
    parent_.assign(n, -1);
    closed_.assign(n, 0);
    open_.clear();
    auto heuristic = [&](std::int32_t c) {
        const float dx = static_cast<float>(std::abs(c % nx - gx));
        const float dy = static_cast<float>(std::abs(c / nx - gy));
        return std::max(dx, dy) + (kSqrt2 - 1.0f) * std::min(dx, dy);
    };
    auto greater = [](const OpenEntry& a, const OpenEntry& b) { return a.f > b.f; };
    g_[static_cast<std::size_t>(start_cell)] = 0.0f;
    open_.push_back({heuristic(start_cell), start_cell});
    while (!open_.empty()) {
        std::pop_heap(open_.begin(), open_.end(), greater);
        const std::int32_t c = open_.back().cell;
        open_.pop_back();
        if (closed_[static_cast<std::size_t>(c)]) {
            continue;
        }
        closed_[static_cast<std::size_t>(c)] = 1;
        if (c == goal_cell) {
            return true;
        }
        const int cx = c % nx;
        const int cy = c / nx;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0) {
                    continue;
                }
                const int mx = cx + dx;
                const int my = cy + dy;
                if (mx < 0 || my < 0 || mx >= nx || my >= ny) {
                    continue;
                }
                const auto m = static_cast<std::size_t>(my) * nx + mx;
                if (blocked_[m] || closed_[m]) {
                    continue;
                }
                // No corner cutting between two blocked cells.
                if (dx != 0 && dy != 0 &&
                    (blocked_[static_cast<std::size_t>(cy) * nx + mx] ||
                     blocked_[static_cast<std::size_t>(my) * nx + cx])) {
                    continue;
                }
                const float ng =
                    g_[static_cast<std::size_t>(c)] + (dx != 0 && dy != 0 ? kSqrt2 : 1.0f);
                if (ng < g_[m]) {
                    g_[m] = ng;
                    parent_[m] = c;
                    if (open_.size() < open_.capacity()) {
                        open_.push_back({ng + heuristic(static_cast<std::int32_t>(m)),
                                         static_cast<std::int32_t>(m)});
                        std::push_heap(open_.begin(), open_.end(), greater);
                    }
                }
            }
        }
    }
    return false;
}

// Cells from goal back to start, then reversed, with the exact end points: into raw_.
void PathPlanner::traceCells(const Grid& grid, LabVec_um start, LabVec_um goal,
                             std::int32_t start_cell, std::int32_t goal_cell) {
    const int nx = grid.nx;
    raw_.clear();
    raw_.push_back(goal);
    for (std::int32_t c = parent_[static_cast<std::size_t>(goal_cell)]; c >= 0 && c != start_cell;
         c = parent_[static_cast<std::size_t>(c)]) {
        raw_.push_back(grid.centre(c % nx, c / nx));
    }
    raw_.push_back(start);
    std::reverse(raw_.begin(), raw_.end());
}

// String pulling: from each anchor of raw_ jump to the farthest node in plain sight.
void PathPlanner::pullString(std::span<const LabVec_um> obstacles, double sight_um,
                             std::vector<LabVec_um>& out) const {
    std::size_t anchor = 0;
    out.push_back(raw_.front());
    while (anchor + 1 < raw_.size()) {
        std::size_t next = anchor + 1;
        for (std::size_t j = raw_.size() - 1; j > anchor + 1; --j) {
            if (segmentFree(raw_[anchor], raw_[j], obstacles, sight_um)) {
                next = j;
                break;
            }
        }
        out.push_back(raw_[next]);
        anchor = next;
    }
}

}  // namespace microsteer::control
