#include "microsteer/pipeline/OverlayBuilder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace microsteer::pipeline {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// 1, 2, 5 x 10^n nearest below `length_um`.
double roundScaleLength_um(double length_um) {
    if (length_um <= 0.0)
        return 0.0;
    const double decade = std::pow(10.0, std::floor(std::log10(length_um)));
    for (double m : {5.0, 2.0, 1.0}) {
        if (m * decade <= length_um)
            return m * decade;
    }
    return decade;
}

std::string formatNumber(double v, int decimals) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    // A value that rounds to zero is written "0", never "-0" (or "-0.0").
    const std::string s = buf;
    if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos)
        return s.substr(1);
    return s;
}

// Polylines are reused slot by slot, so their point buffers keep their capacity from frame
// to frame; the slots not used this frame are trimmed at the end.
class PolylineSlots {
  public:
    explicit PolylineSlots(std::vector<OverlayPolyline>& lines) : lines_(lines) {}
    ~PolylineSlots() { lines_.resize(used_); }
    PolylineSlots(const PolylineSlots&) = delete;
    PolylineSlots& operator=(const PolylineSlots&) = delete;

    OverlayPolyline& next() {
        if (used_ == lines_.size())
            lines_.emplace_back();
        OverlayPolyline& p = lines_[used_++];
        p.points_px.clear();
        p.closed = false;
        return p;
    }

  private:
    std::vector<OverlayPolyline>& lines_;
    std::size_t used_{0};
};

double frameWidth_px(const LoopSnapshot& snap) {
    return snap.frame && !snap.frame->image.empty() ? snap.frame->image.cols : 0.0;
}

// How far from the robot a tracked particle still counts as the robot (robotParticleId).
constexpr double kIdentityRadius_um = 3.0;

// An upper bound of a line's width per character, in text heights, for both painters:
// OpenCV's Hershey simplex (the wider of the two: about 0.75 on average, capitals up to 0.9)
// and the screen's sans font. Only used to keep the HUD's two blocks apart, so wide is safe.
constexpr double kMaxAdvancePerHeight = 0.9;
// Line pitch of the taller painter (OpenCV's: 1.4 heights), and the gap between blocks.
constexpr double kLinePitchPerHeight = 1.4;
constexpr double kBlockGapPerHeight = 0.8;
constexpr double kHudMargin_px = 10.0;
constexpr double kMinHudText_px = 8.0;
const OverlayColor kHudGrey{160, 165, 172, 255};

double blockWidth(const std::vector<std::string>& lines, double height_px) {
    std::size_t chars = 0;
    for (const std::string& l : lines) {
        std::size_t n = 0;
        for (unsigned char c : l)
            n += (c & 0xC0) != 0x80 ? 1 : 0;  // UTF-8: count characters, not bytes
        chars = std::max(chars, n);
    }
    return static_cast<double>(chars) * height_px * kMaxAdvancePerHeight;
}

std::string joinLines(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& l : lines)
        text += (text.empty() ? "" : "\n") + l;
    return text;
}

// The HUD: measurements at the top left, the safety state at the top right. Where the frame is
// too narrow for both side by side, the measurements go below the safety state, and where one
// line is wider than the frame, the text shrinks: the two never overlap.
void appendHud(const LoopSnapshot& snap, const OverlayStyle& style, const HudStatus& status,
               OverlayScene& out) {
    const TelemetrySample& t = snap.telemetry;
    const bool current = !status.replaces_measurements.has_value();
    std::vector<std::string> left;
    left.push_back(current ? formatNumber(snap.statistics.fps, 1) + " fps  latency " +
                                 formatNumber(t.loop_latency_ms, 1) + " ms"
                           : *status.replaces_measurements);
    left.push_back("mode " + std::string(t.mode.empty() ? "-" : t.mode));
    // A confidence, not an error bar: it says how sure the estimator is (0-100 %).
    left.push_back("offset " + formatNumber(t.offset_estimate_rad * kDegPerRad, 0) +
                   "\u00b0  confidence " + formatNumber(t.offset_confidence * 100.0, 0) + " %");
    std::vector<std::string> right{t.armed ? "ARMED" : "DISARMED"};
    if (snap.simulation)
        right.emplace_back("SIMULATION");

    const double frame_w = frameWidth_px(snap);
    double h = style.hud_text_px;
    const double usable = frame_w - 2.0 * kHudMargin_px;
    const double widest = std::max(blockWidth(left, h), blockWidth(right, h));
    if (frame_w > 0.0 && widest > usable)
        h = std::max(kMinHudText_px, h * usable / widest);
    const bool side_by_side =
        frame_w <= 0.0 ||
        blockWidth(left, h) + blockWidth(right, h) + 3.0 * kHudMargin_px <= frame_w;
    const double right_h = static_cast<double>(right.size()) * h * kLinePitchPerHeight;

    OverlayText measurements;
    measurements.layer = OverlayLayer::Hud;
    measurements.anchor = OverlayAnchor::TopLeft;
    measurements.at_px = {kHudMargin_px,
                          kHudMargin_px + (side_by_side ? 0.0 : right_h + kBlockGapPerHeight * h)};
    measurements.height_px = h;
    measurements.color = current ? style.hud : kHudGrey;
    measurements.text = joinLines(left);
    out.texts.push_back(std::move(measurements));

    OverlayText safety;
    safety.layer = OverlayLayer::Hud;
    safety.anchor = OverlayAnchor::TopRight;
    safety.at_px = {kHudMargin_px, kHudMargin_px};
    safety.height_px = h;
    // Not current (stalled, stopped): the last known state, greyed like the measurements.
    safety.color = !current ? kHudGrey : t.armed ? style.hud_armed : style.hud;
    safety.text = joinLines(right);
    out.texts.push_back(std::move(safety));
}

}  // namespace

void buildOverlayScene(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    buildOverlayScene(snap, style, HudStatus{}, out);
}

std::optional<int> robotParticleId(const LoopSnapshot& snap) {
    const TelemetrySample& t = snap.telemetry;
    if (t.track_state != RobotTrackState::Tracking && t.track_state != RobotTrackState::Coasting)
        return std::nullopt;
    // The particle list lags the robot by up to one full detection (0.1 s, about 1 µm).
    const double radius_px = snap.image_to_lab.toPixels(kIdentityRadius_um);
    std::optional<int> id;
    double best = radius_px;
    for (const ParticleRecord& p : snap.particles) {
        const double d = std::hypot(p.x_px - t.robot_px.x, p.y_px - t.robot_px.y);
        if (d <= best) {
            best = d;
            id = p.particle;
        }
    }
    return id;
}

std::string robotLabel(const LoopSnapshot& snap) {
    const std::optional<int> id = robotParticleId(snap);
    return id ? "robot #" + std::to_string(*id) : std::string("robot");
}

namespace {

// The steps of buildOverlayScene, in the order they draw (later ones on top).

void addDetections(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    for (const ParticleRecord& p : snap.particles) {
        out.circles.push_back({OverlayLayer::Detections, PixelVec{p.x_px, p.y_px},
                               style.detection_radius_px, 1.0, style.detection});
    }
}

// The selected robot's ring, its label and its velocity arrow.
void addRobot(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    const TelemetrySample& t = snap.telemetry;
    out.circles.push_back({OverlayLayer::Selection, t.robot_px, style.selection_radius_px,
                           t.track_state == RobotTrackState::Coasting ? 1.0 : 2.5,
                           style.selection});
    OverlayText id;
    id.layer = OverlayLayer::Selection;
    id.anchor = OverlayAnchor::Image;
    id.at_px = t.robot_px + PixelVec{style.selection_radius_px + 3.0, -style.selection_radius_px};
    id.text = robotLabel(snap) + (t.track_state == RobotTrackState::Coasting ? " (coasting)" : "");
    id.height_px = style.hud_text_px * 0.8;
    id.color = style.selection;
    out.texts.push_back(std::move(id));

    const PixelVec v_px = map.displacementToPixels(t.velocity_um_s * style.velocity_arrow_s);
    out.arrows.push_back(
        {OverlayLayer::Velocity, t.robot_px, t.robot_px + v_px, 2.0, style.velocity});
}

void addSearchRegion(const LoopSnapshot& snap, const OverlayStyle& style,
                     PolylineSlots& polylines) {
    // The selected robot's search region: what the ROI size in the Tracking panel changes.
    if (snap.search_region_px) {
        const PixelVec a = snap.search_region_px->top_left_px;
        const PixelVec b = a + snap.search_region_px->size_px;
        OverlayPolyline& region = polylines.next();
        region.layer = OverlayLayer::Selection;
        region.points_px.assign({a, PixelVec{b.x, a.y}, b, PixelVec{a.x, b.y}});
        region.closed = true;
        region.thickness_px = 1.0;
        region.color = style.search_region;
    }
}

void addTrail(const LoopSnapshot& snap, const OverlayStyle& style, PolylineSlots& polylines) {
    if (snap.trail_px.size() >= 2) {
        OverlayPolyline& trail = polylines.next();
        trail.layer = OverlayLayer::Trail;
        trail.points_px.assign(snap.trail_px.begin(), snap.trail_px.end());
        trail.thickness_px = style.line_px;
        trail.color = style.trail;
    }
}

void addFieldArrow(const LoopSnapshot& snap, const OverlayStyle& style, bool has_robot,
                   OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    const TelemetrySample& t = snap.telemetry;
    // The field's in-plane direction and magnitude (the lab frame is y up: convert).
    const LabVec_um b_in_plane{t.field_commanded_mT.x, t.field_commanded_mT.y};
    if (t.field_on && b_in_plane.norm() > 0.0) {
        // Without a robot the arrow sits in the bottom-right corner, clear of the HUD.
        const double corner_px = 20.0 + style.field_arrow_px_per_mT * 3.0;
        const PixelVec origin =
            has_robot && style.field_arrow_at_robot
                ? t.robot_px
                : PixelVec{frameWidth_px(snap) - corner_px, map.imageHeight_px() - corner_px};
        const PixelVec dir_px = map.displacementToPixels(b_in_plane.normalized()).normalized();
        const double len_px = b_in_plane.norm() * style.field_arrow_px_per_mT;
        out.arrows.push_back(
            {OverlayLayer::Field, origin, origin + dir_px * len_px, 2.0, style.field});
    }
}

// The current target (small) and the goal (large).
void addTargets(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    const TelemetrySample& t = snap.telemetry;
    if (t.has_target) {
        out.markers.push_back({OverlayLayer::Target, map.toPixels(t.target_um),
                               style.target_size_px * 0.6, 1.5, style.target});
    }
    if (snap.goal_um) {
        out.markers.push_back({OverlayLayer::Target, map.toPixels(*snap.goal_um),
                               style.target_size_px, 2.0, style.target});
    }
}

// The user's path and its nodes: the current one larger, the reached ones in their colour.
void addPath(const LoopSnapshot& snap, const OverlayStyle& style, PolylineSlots& polylines,
             OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    const TelemetrySample& t = snap.telemetry;
    if (snap.path_nodes_um.size() >= 2) {
        OverlayPolyline& path = polylines.next();
        path.layer = OverlayLayer::Path;
        path.points_px.reserve(snap.path_nodes_um.size());
        for (LabVec_um n : snap.path_nodes_um)
            path.points_px.push_back(map.toPixels(n));
        path.thickness_px = style.line_px;
        path.color = style.path;
    }
    for (std::size_t i = 0; i < snap.path_nodes_um.size(); ++i) {
        const int idx = static_cast<int>(i);
        const bool current = idx == t.node_index;
        const bool reached = t.node_index >= 0 && idx < t.node_index;
        out.circles.push_back(
            {OverlayLayer::Path, map.toPixels(snap.path_nodes_um[i]),
             current ? style.node_radius_px * 1.6 : style.node_radius_px, current ? 2.0 : -1.0,
             current ? style.path_node_current : (reached ? style.path_node_reached : style.path)});
    }
}

void addPlannedPath(const LoopSnapshot& snap, const OverlayStyle& style, PolylineSlots& polylines) {
    const ImageToLab& map = snap.image_to_lab;
    if (snap.planned_path_um.size() >= 2) {
        OverlayPolyline& planned = polylines.next();
        planned.layer = OverlayLayer::PlannedPath;
        planned.points_px.reserve(snap.planned_path_um.size());
        for (LabVec_um n : snap.planned_path_um)
            planned.points_px.push_back(map.toPixels(n));
        planned.thickness_px = style.line_px;
        planned.color = style.planned_path;
    }
}

void addObstacles(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    for (LabVec_um o : snap.obstacles_um) {
        out.circles.push_back({OverlayLayer::Obstacles, map.toPixels(o),
                               map.toPixels(snap.obstacle_radius_um), 1.0, style.obstacle});
    }
}

void setScaleBar(const LoopSnapshot& snap, const OverlayStyle& style, OverlayScene& out) {
    const ImageToLab& map = snap.image_to_lab;
    const double width_px = frameWidth_px(snap);
    const double bar_um = style.scale_bar_um > 0.0
                              ? style.scale_bar_um
                              : roundScaleLength_um(map.toMicrons(width_px / 5.0));
    if (bar_um > 0.0) {
        out.scale_bar.length_px = map.toPixels(bar_um);
        out.scale_bar.label = formatNumber(bar_um, bar_um < 1.0 ? 1 : 0) + " µm";
        out.scale_bar.color = style.scale_bar;
    }
}

}  // namespace

void buildOverlayScene(const LoopSnapshot& snap, const OverlayStyle& style, const HudStatus& status,
                       OverlayScene& out) {
    out.circles.clear();
    out.arrows.clear();
    out.markers.clear();
    out.texts.clear();
    out.scale_bar = {};
    PolylineSlots polylines(out.polylines);
    const TelemetrySample& t = snap.telemetry;
    const bool has_robot =
        t.track_state == RobotTrackState::Tracking || t.track_state == RobotTrackState::Coasting;

    addDetections(snap, style, out);
    if (has_robot)
        addRobot(snap, style, out);
    addSearchRegion(snap, style, polylines);
    addTrail(snap, style, polylines);
    addFieldArrow(snap, style, has_robot, out);
    addTargets(snap, style, out);
    addPath(snap, style, polylines, out);
    addPlannedPath(snap, style, polylines);
    addObstacles(snap, style, out);
    setScaleBar(snap, style, out);
    appendHud(snap, style, status, out);
}

}  // namespace microsteer::pipeline
