#include "SnapshotScene.h"

#include "microsteer/pipeline/OverlayBuilder.h"

namespace microsteer::ui {

void buildSnapshotScene(const pipeline::LoopSnapshot& snapshot, OverlayScene& scene) {
    // The default style is the recording's: screen and annotated video look the same.
    pipeline::buildOverlayScene(snapshot, pipeline::OverlayStyle{}, scene);
}

}  // namespace microsteer::ui
