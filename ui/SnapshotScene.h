#pragma once
// The overlay scene the window draws for a snapshot: pipeline::buildOverlayScene, the one
// description of the overlays, shared with the annotated recording.

#include "microsteer/core/OverlayScene.h"
#include "microsteer/pipeline/LoopSnapshot.h"

namespace microsteer::ui {

void buildSnapshotScene(const pipeline::LoopSnapshot& snapshot, OverlayScene& scene);

}  // namespace microsteer::ui
