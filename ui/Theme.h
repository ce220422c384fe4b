#pragma once
// The instrument look: Fusion with a dark palette (the video stays the brightest thing on
// screen), a red STOP button, an amber SIMULATION badge.

class QApplication;

namespace microsteer::ui {

void applyInstrumentTheme(QApplication& app);

}  // namespace microsteer::ui
