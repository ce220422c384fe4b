#pragma once
// The overlay scene the window draws for a snapshot. The one description of the overlays is
// pipeline::buildOverlayScene (shared with the annotated recording); until that builder is in
// the tree this falls back to a minimal scene of the same primitives (detections, selection,
// trail, velocity, target, path, scale bar, HUD).

#include "microsteer/core/OverlayScene.h"
#include "microsteer/pipeline/LoopSnapshot.h"

namespace microsteer::ui {

void buildSnapshotScene(const pipeline::LoopSnapshot& snapshot, OverlayScene& scene);

}  // namespace microsteer::ui
