#include "microsteer/core/OverlayScene.h"

namespace microsteer {

const char* toString(OverlayLayer layer) {
    switch (layer) {
        case OverlayLayer::Detections: return "detections";
        case OverlayLayer::Selection: return "selection";
        case OverlayLayer::Trail: return "trail";
        case OverlayLayer::Velocity: return "velocity";
        case OverlayLayer::Field: return "field";
        case OverlayLayer::Target: return "target";
        case OverlayLayer::Path: return "path";
        case OverlayLayer::PlannedPath: return "planned path";
        case OverlayLayer::Obstacles: return "obstacles";
        case OverlayLayer::ScaleBar: return "scale bar";
        case OverlayLayer::Hud: return "HUD";
    }
    return "unknown";
}

}  // namespace microsteer
