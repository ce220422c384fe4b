#include "microsteer/pipeline/AnnotatedSnapshot.h"

#include <opencv2/core/mat.hpp>

#include "microsteer/pipeline/OverlayBuilder.h"
#include "microsteer/record/OverlayPainterCv.h"
#include "microsteer/record/Snapshot.h"

namespace microsteer::pipeline {

Result<void> saveAnnotatedSnapshotPng(const LoopSnapshot& snapshot,
                                      const std::filesystem::path& path,
                                      const OverlayVisibility& visibility) {
    if (!snapshot.frame || snapshot.frame->image.empty())
        return makeError(ErrorCategory::Fatal,
                         "snapshot " + path.string() + ": no frame has been processed yet");
    OverlayScene scene;
    buildOverlayScene(snapshot, OverlayStyle{}, scene);
    cv::Mat annotated;
    record::OverlayPainterCv{visibility}.render(snapshot.frame->image, scene, annotated);
    return record::saveSnapshotPng(annotated, path);
}

}  // namespace microsteer::pipeline
