#include "SnapshotScene.h"

#include <cstdio>
#include <numbers>
#include <string>

namespace microsteer::ui {

namespace {
constexpr OverlayColor kDetection{120, 200, 255, 200};
constexpr OverlayColor kSelection{0, 230, 118, 255};
constexpr OverlayColor kTarget{255, 64, 129, 255};
constexpr OverlayColor kPath{255, 196, 0, 230};
constexpr OverlayColor kText{235, 238, 240, 255};
// A 4.7 µm bead drawn with some room around it.
constexpr double kDetectionRadius_um = 4.0;
constexpr double kScaleBar_um = 50.0;
}  // namespace

void buildSnapshotScene(const pipeline::LoopSnapshot& s, OverlayScene& scene) {
    scene.clear();
    const ImageToLab& map = s.image_to_lab;
    const double r_px = map.toPixels(kDetectionRadius_um);
    for (const ParticleRecord& p : s.particles) {
        scene.circles.push_back(
            {OverlayLayer::Detections, PixelVec{p.x_px, p.y_px}, r_px, 1.0, kDetection});
    }
    const TelemetrySample& t = s.telemetry;
    const bool tracking =
        t.track_state == RobotTrackState::Tracking || t.track_state == RobotTrackState::Coasting;
    if (tracking) {
        scene.circles.push_back({OverlayLayer::Selection, t.robot_px, r_px * 1.6, 2.5, kSelection});
        scene.texts.push_back({OverlayLayer::Selection, OverlayAnchor::Image,
                               t.robot_px + PixelVec{r_px * 1.8, -r_px * 1.8},
                               "#" + std::to_string(t.robot_id), 14.0, kSelection});
        const PixelVec v_px = map.displacementToPixels(t.velocity_um_s);
        scene.arrows.push_back(
            {OverlayLayer::Velocity, t.robot_px, t.robot_px + v_px * 2.0, 2.0, kSelection});
    }
    if (s.trail_px.size() >= 2) {
        scene.polylines.push_back(
            {OverlayLayer::Trail, s.trail_px, 1.5, false, OverlayColor{0, 230, 118, 140}});
    }
    if (s.path_nodes_um.size() >= 2) {
        OverlayPolyline path{OverlayLayer::Path, {}, 2.0, false, kPath};
        for (const LabVec_um& n : s.path_nodes_um) {
            path.points_px.push_back(map.toPixels(n));
            scene.circles.push_back({OverlayLayer::Path, map.toPixels(n), 2.0, -1.0, kPath});
        }
        scene.polylines.push_back(std::move(path));
    }
    if (s.goal_um) {
        scene.markers.push_back(
            {OverlayLayer::Target, map.toPixels(*s.goal_um), 3.0 * r_px, 2.5, kTarget});
    }
    scene.scale_bar = {map.toPixels(kScaleBar_um), "50 µm", kText};
    char hud[256];
    std::snprintf(hud, sizeof hud, "%.1f fps  latency %.1f ms\n%s  %s\noffset %.0f° (%.0f %%)",
                  s.statistics.fps, s.statistics.latency_ms_median,
                  t.mode.empty() ? "-" : std::string(t.mode).c_str(),
                  t.armed ? "ARMED" : "disarmed", t.offset_estimate_rad * 180.0 / std::numbers::pi,
                  100.0 * t.offset_confidence);
    scene.texts.push_back(
        {OverlayLayer::Hud, OverlayAnchor::TopLeft, PixelVec{0, 0}, hud, 13.0, kText});
}

}  // namespace microsteer::ui
