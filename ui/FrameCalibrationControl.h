#pragma once
// Loop > Calibrate camera-to-coil frame: runs calibrate-frame (pipeline/FrameCalibration.h)
// with the selected robot on the running loop (it arms the coils: choosing the action is the
// explicit request), reports each heading in the status bar, and when it ends shows its result
// in a dialog that stays open beside the video: the rotation and mirror found, the residuals,
// and Apply, which sets coils.camera_rotation_deg and coils.camera_mirror for the session
// (Session > Export saves them). A result that is not confident cannot be applied.

#include <QObject>
#include <QPointer>
#include <QString>

#include "LoopPort.h"

class QAction;
class QMessageBox;
class QWidget;

namespace microsteer::ui {

class FrameCalibrationControl : public QObject {
    Q_OBJECT
  public:
    FrameCalibrationControl(LoopPort& loop, QWidget* parent);

    QAction* action() const { return action_; }
    // Called with each new snapshot the window shows.
    void watch(const pipeline::LoopSnapshot* snapshot);
    // The result dialog while it is open (tests, screenshots); nullptr otherwise.
    QMessageBox* resultDialog() const;

  signals:
    // A line for the status bar, shown for `timeout_ms`.
    void status(const QString& text, int timeout_ms);

  private:
    void start();
    void showResult(const pipeline::FrameCalibrationStatus& result);

    LoopPort& loop_;
    QWidget* parent_;
    QAction* action_{nullptr};
    QPointer<QMessageBox> dialog_;
    bool requested_{false};  // started here; the loop has not reported it running yet
    bool running_{false};
    int headings_done_{-1};
    const pipeline::LoopSnapshot* last_{nullptr};
};

}  // namespace microsteer::ui
