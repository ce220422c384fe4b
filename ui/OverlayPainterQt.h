#pragma once
// Draws an OverlayScene with QPainter over the video view: the on-screen twin of the OpenCV
// painter that annotates recordings, so both show the same thing. Image-anchored primitives go
// through the view transform; corner-anchored texts (the HUD) stick to the widget's corners so
// they stay readable at any zoom. Line widths are in screen pixels (cosmetic): a 1 px circle
// stays 1 px when zoomed in, as an instrument's reticle does.

#include <QSize>

#include "ViewTransform.h"
#include "microsteer/core/OverlayScene.h"

class QPainter;

namespace microsteer::ui {

void paintOverlayScene(QPainter& painter, const OverlayScene& scene,
                       const OverlayVisibility& visibility, const ViewTransform& transform,
                       QSize widget);

}  // namespace microsteer::ui
