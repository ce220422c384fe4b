#pragma once
// The main window: the video view in the middle, docked panels around it, a toolbar with the
// STOP button and the SIMULATION badge. It polls the loop's newest snapshot with a timer
// (never more than 60 Hz), turns the view's gestures into loop commands, and stops the loop
// when it closes.

#include <QMainWindow>

#include <functional>
#include <memory>

#include "LoopPort.h"
#include "microsteer/core/OverlayScene.h"

class QLabel;
class QTimer;
class QAction;
class QPushButton;

namespace microsteer::ui {

class VideoView;
class CurrentBars;
class PlotsPanel;
class ControlPanel;
class TrackingPanel;
class RecordControl;
class SourcePanel;
class CoilsPanel;

// Fills the overlay scene for a snapshot (pipeline::buildOverlayScene in the app).
using SceneBuilder = std::function<void(const pipeline::LoopSnapshot&, OverlayScene&)>;

class MainWindow : public QMainWindow {
    Q_OBJECT
  public:
    MainWindow(LoopPort& loop, SceneBuilder build_scene, QWidget* parent = nullptr);
    ~MainWindow() override;

    VideoView* videoView() const { return view_; }
    // Polls the loop once (the timer calls this; tests call it to step deterministically).
    void refresh();
    // How far (µm) from a robot a click still selects it.
    void setSelectRadius_um(double radius_um) { select_radius_um_ = radius_um; }
    QAction* emergencyStopAction() const { return stop_action_; }
    QAction* armAction() const { return arm_action_; }
    ControlPanel* controlPanel() const { return control_; }
    TrackingPanel* trackingPanel() const { return tracking_; }
    RecordControl* recordControl() const { return record_; }
    SourcePanel* sourcePanel() const { return source_; }
    CoilsPanel* coilsPanel() const { return coils_; }
    // The devices did not open at start-up: says so in the error strip with what to do.
    void showStartFailure(const QString& source_spec, const QString& coil_spec,
                          const QString& message);
    // Session > Export / Import without the file dialog; false (and the error strip) on error.
    bool exportSettingsTo(const QString& path);
    bool importSettingsFrom(const QString& path);
    // Session > Save snapshot without the dialog: the frame on screen with the overlays that are
    // switched on, at the camera's resolution, as PNG; false (and the error strip) on error.
    bool saveSnapshotTo(const QString& path);

  signals:
    void closed();

  protected:
    void closeEvent(QCloseEvent* event) override;

  private:
    void buildActions();
    void buildDocks();
    void buildStatusBar();
    void showSnapshot(const std::shared_ptr<const pipeline::LoopSnapshot>& snapshot);
    void showMessage(const QString& text, bool is_error);
    void onCursor(std::optional<PixelVec> at_px);
    void emergencyStop();
    // Dock layout and geometry into QSettings (on close and on destruction).
    void saveLayout();
    void onDevicesFailed(const QString& message);
    void onDevicesStarted(const QString& what);

    LoopPort& loop_;
    SceneBuilder build_scene_;
    VideoView* view_{nullptr};
    QTimer* poll_timer_{nullptr};
    std::shared_ptr<const pipeline::LoopSnapshot> shown_;
    double select_radius_um_{10.0};
    bool estop_latched_{false};  // keeps the STOP banner up until the next Arm
    // A failed session action (import, export, recording) stays in the error strip until the next
    // one succeeds.
    QString session_error_;

    QAction* stop_action_{nullptr};
    QAction* arm_action_{nullptr};
    QAction* disarm_action_{nullptr};
    QLabel* badge_{nullptr};
    QAction* badge_action_{nullptr};
    QLabel* banner_{nullptr};
    QLabel* fps_label_{nullptr};
    QLabel* cursor_label_{nullptr};
    QLabel* state_label_{nullptr};
    QLabel* source_label_{nullptr};
    QLabel* coil_status_label_{nullptr};
    QLabel* robot_label_{nullptr};
    CurrentBars* bars_{nullptr};
    PlotsPanel* plots_{nullptr};
    ControlPanel* control_{nullptr};
    TrackingPanel* tracking_{nullptr};
    RecordControl* record_{nullptr};
    SourcePanel* source_{nullptr};
    CoilsPanel* coils_{nullptr};
};

}  // namespace microsteer::ui
