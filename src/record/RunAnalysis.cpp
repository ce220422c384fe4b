#include "microsteer/record/RunAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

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

}  // namespace

Result<RunMetrics> analyzeRun(const std::filesystem::path& path, double reach_radius_um) {
    auto table = CsvTable::read(path);
    if (!table)
        return table.error();
    const CsvTable& csv = *table;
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
    std::map<std::string, std::size_t> col;
    for (const char* name : required) {
        const auto c = csv.column(name);
        if (!c) {
            return makeError(ErrorCategory::InvalidArgument,
                             path.string() + " has no column '" + name +
                                 "': is it a microsteer telemetry CSV (…-telemetry.csv)?");
        }
        col[name] = *c;
    }
    RunMetrics m;
    m.rows = csv.rows();
    if (m.rows == 0)
        return m;
    auto& s = m.series;
    std::optional<double> target_since_s;
    std::optional<LabVec_um> last_pos;
    // Node positions as seen in the telemetry (the target while steering to that node).
    std::map<int, LabVec_um> nodes;
    std::optional<LabVec_um> segment_start;
    std::optional<LabVec_um> last_target;
    double speed_sum = 0.0, speed_max = 0.0, ct_sq = 0.0, ct_max = 0.0;
    std::size_t speed_n = 0, ct_n = 0;
    for (std::size_t r = 0; r < csv.rows(); ++r) {
        const double t = csv.number(r, col["t_s"]);
        const LabVec_um pos{csv.number(r, col["x_um"]), csv.number(r, col["y_um"])};
        const LabVec_um vel{csv.number(r, col["vx_um_s"]), csv.number(r, col["vy_um_s"])};
        const LabVec_um target{csv.number(r, col["target_x_um"]),
                               csv.number(r, col["target_y_um"])};
        const double node_d = csv.number(r, col["node_index"]);
        const int node = std::isfinite(node_d) ? static_cast<int>(node_d) : -1;
        const double dist = csv.number(r, col["distance_to_goal_um"]);
        const bool tracked = std::isfinite(pos.x) && std::isfinite(pos.y);
        const bool has_target = std::isfinite(target.x) && std::isfinite(target.y);

        s.t_s.push_back(t);
        s.offset_deg.push_back(csv.number(r, col["offset_deg"]));
        s.offset_confidence.push_back(csv.number(r, col["offset_confidence"]));
        double speed = kNaN;
        if (tracked) {
            ++m.tracked_rows;
            speed = vel.norm();
            if (last_pos)
                m.path_length_um += (pos - *last_pos).norm();
            last_pos = pos;
            if (std::isfinite(speed)) {
                speed_sum += speed;
                speed_max = std::max(speed_max, speed);
                ++speed_n;
            }
        }
        s.speed_um_s.push_back(speed);
        double ct = kNaN;
        if (has_target) {
            if (!target_since_s)
                target_since_s = t;
            if (node >= 0 && !nodes.count(node))
                nodes[node] = target;
            // A new single target (or the first) starts a new segment where the robot is.
            if (!last_target || (node < 0 && (target - *last_target).norm() > 1e-9)) {
                segment_start = tracked ? std::optional<LabVec_um>(pos) : std::nullopt;
            }
            last_target = target;
            if (tracked) {
                std::optional<LabVec_um> from = segment_start;
                if (node >= 1 && nodes.count(node - 1))
                    from = nodes[node - 1];
                if (from) {
                    ct = distanceToSegment(pos, *from, target);
                    ct_sq += ct * ct;
                    ct_max = std::max(ct_max, ct);
                    ++ct_n;
                }
            }
            if (std::isfinite(dist)) {
                m.final_distance_to_goal_um = dist;
                if (!m.time_to_target_s && dist <= reach_radius_um) {
                    m.time_to_target_s = t - *target_since_s;
                }
            }
        }
        s.cross_track_um.push_back(ct);
        s.distance_to_goal_um.push_back(has_target ? dist : kNaN);
    }
    m.duration_s = s.t_s.back() - s.t_s.front();
    if (speed_n > 0) {
        m.speed_mean_um_s = speed_sum / static_cast<double>(speed_n);
        m.speed_max_um_s = speed_max;
    }
    if (ct_n > 0) {
        m.cross_track_rms_um = std::sqrt(ct_sq / static_cast<double>(ct_n));
        m.cross_track_max_um = ct_max;
    }
    for (std::size_t i = s.offset_deg.size(); i-- > 0;) {
        if (std::isfinite(s.offset_deg[i])) {
            m.offset_final_deg = s.offset_deg[i];
            m.offset_final_confidence = s.offset_confidence[i];
            break;
        }
    }
    return m;
}

}  // namespace microsteer::record
