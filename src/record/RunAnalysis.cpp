#include "microsteer/record/RunAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>

#include "microsteer/core/Vec2.h"
#include "microsteer/record/CsvTable.h"

namespace microsteer::record {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double distanceToSegment(LabVec_um p, LabVec_um a, LabVec_um b) {
    const LabVec_um ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0.0)
        return (p - a).norm();
    const double u = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    return (p - (a + ab * u)).norm();
}

using Columns = std::map<std::string, std::size_t>;

// The telemetry columns the analysis reads, by name; an error names the first one missing.
Result<Columns> findColumns(const CsvTable& csv, const std::filesystem::path& path) {
    const char* required[] = {"t_s",
                              "x_um",
                              "y_um",
                              "vx_um_s",
                              "vy_um_s",
                              "target_x_um",
                              "target_y_um",
                              "node_index",
                              "distance_to_goal_um",
                              "offset_deg",
                              "offset_confidence"};
    Columns col;
    for (const char* name : required) {
        const auto c = csv.column(name);
        if (!c) {
            return makeError(ErrorCategory::InvalidArgument,
                             path.string() + " has no column '" + name +
                                 "': is it a microsteer telemetry CSV (…-telemetry.csv)?");
        }
        col[name] = *c;
    }
    return col;
}

// One telemetry row, as the analysis reads it (NaN where the loop wrote nothing).
struct TelemetryRow {
    double t_s;
    LabVec_um pos;
    LabVec_um vel;
    LabVec_um target;
    int node;  // -1: no path node
    double distance_to_goal_um;
    bool tracked;
    bool has_target;
};

TelemetryRow readRow(const CsvTable& csv, const Columns& col, std::size_t r) {
    TelemetryRow row{};
    row.t_s = csv.number(r, col.at("t_s"));
    row.pos = LabVec_um{csv.number(r, col.at("x_um")), csv.number(r, col.at("y_um"))};
    row.vel = LabVec_um{csv.number(r, col.at("vx_um_s")), csv.number(r, col.at("vy_um_s"))};
    row.target =
        LabVec_um{csv.number(r, col.at("target_x_um")), csv.number(r, col.at("target_y_um"))};
    const double node_d = csv.number(r, col.at("node_index"));
    row.node = std::isfinite(node_d) ? static_cast<int>(node_d) : -1;
    row.distance_to_goal_um = csv.number(r, col.at("distance_to_goal_um"));
    row.tracked = std::isfinite(row.pos.x) && std::isfinite(row.pos.y);
    row.has_target = std::isfinite(row.target.x) && std::isfinite(row.target.y);
    return row;
}

// What the rows so far add up to: path length, speed and cross-track sums, the segments.
class RunAccumulator {
  public:
    explicit RunAccumulator(double reach_radius_um) : reach_radius_um_(reach_radius_um) {}

    // The row's speed (NaN when untracked); counts the tracked row and its path length.
    double addMotion(const TelemetryRow& row, RunMetrics& m) {
        double speed = kNaN;
        if (row.tracked) {
            ++m.tracked_rows;
            speed = row.vel.norm();
            if (last_pos_)
                m.path_length_um += (row.pos - *last_pos_).norm();
            last_pos_ = row.pos;
            if (std::isfinite(speed)) {
                speed_sum_ += speed;
                speed_max_ = std::max(speed_max_, speed);
                ++speed_n_;
            }
        }
        return speed;
    }

    // The row's cross-track error (NaN without a target or a segment start); notes the time
    // to the target and the last distance to the goal.
    double addTarget(const TelemetryRow& row, RunMetrics& m) {
        double ct = kNaN;
        if (!row.has_target)
            return ct;
        if (!target_since_s_)
            target_since_s_ = row.t_s;
        if (row.node >= 0 && !nodes_.count(row.node))
            nodes_[row.node] = row.target;
        // A new single target (or the first) starts a new segment where the robot is.
        if (!last_target_ || (row.node < 0 && (row.target - *last_target_).norm() > 1e-9)) {
            segment_start_ = row.tracked ? std::optional<LabVec_um>(row.pos) : std::nullopt;
        }
        last_target_ = row.target;
        if (row.tracked) {
            std::optional<LabVec_um> from = segment_start_;
            if (row.node >= 1 && nodes_.count(row.node - 1))
                from = nodes_[row.node - 1];
            if (from) {
                ct = distanceToSegment(row.pos, *from, row.target);
                ct_sq_ += ct * ct;
                ct_max_ = std::max(ct_max_, ct);
                ++ct_n_;
            }
        }
        const double dist = row.distance_to_goal_um;
        if (std::isfinite(dist)) {
            m.final_distance_to_goal_um = dist;
            if (!m.time_to_target_s && dist <= reach_radius_um_) {
                m.time_to_target_s = row.t_s - *target_since_s_;
            }
        }
        return ct;
    }

    void finish(RunMetrics& m) const {
        if (speed_n_ > 0) {
            m.speed_mean_um_s = speed_sum_ / static_cast<double>(speed_n_);
            m.speed_max_um_s = speed_max_;
        }
        if (ct_n_ > 0) {
            m.cross_track_rms_um = std::sqrt(ct_sq_ / static_cast<double>(ct_n_));
            m.cross_track_max_um = ct_max_;
        }
    }

  private:
    double reach_radius_um_;
    std::optional<double> target_since_s_;
    std::optional<LabVec_um> last_pos_;
    // Node positions as seen in the telemetry (the target while steering to that node).
    std::map<int, LabVec_um> nodes_;
    std::optional<LabVec_um> segment_start_;
    std::optional<LabVec_um> last_target_;
    double speed_sum_ = 0.0, speed_max_ = 0.0, ct_sq_ = 0.0, ct_max_ = 0.0;
    std::size_t speed_n_ = 0, ct_n_ = 0;
};

// The last offset estimate the run had, with its confidence.
void setFinalOffset(RunMetrics& m) {
    const auto& s = m.series;
    for (std::size_t i = s.offset_deg.size(); i-- > 0;) {
        if (std::isfinite(s.offset_deg[i])) {
            m.offset_final_deg = s.offset_deg[i];
            m.offset_final_confidence = s.offset_confidence[i];
            break;
        }
    }
}

}  // namespace

Result<RunMetrics> analyzeRun(const std::filesystem::path& path, double reach_radius_um) {
    auto table = CsvTable::read(path);
    if (!table)
        return table.error();
    const CsvTable& csv = *table;
    const Result<Columns> col = findColumns(csv, path);
    if (!col)
        return col.error();
    RunMetrics m;
    m.rows = csv.rows();
    if (m.rows == 0)
        return m;
    auto& s = m.series;
    RunAccumulator sums(reach_radius_um);
    for (std::size_t r = 0; r < csv.rows(); ++r) {
        const TelemetryRow row = readRow(csv, *col, r);
        s.t_s.push_back(row.t_s);
        s.offset_deg.push_back(csv.number(r, col->at("offset_deg")));
        s.offset_confidence.push_back(csv.number(r, col->at("offset_confidence")));
        s.speed_um_s.push_back(sums.addMotion(row, m));
        s.cross_track_um.push_back(sums.addTarget(row, m));
        s.distance_to_goal_um.push_back(row.has_target ? row.distance_to_goal_um : kNaN);
    }
    m.duration_s = s.t_s.back() - s.t_s.front();
    sums.finish(m);
    setFinalOffset(m);
    return m;
}

}  // namespace microsteer::record
