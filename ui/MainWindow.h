#pragma once
// The main window: the video in the middle with the docked panels in one column beside it, a
// toolbar with the STOP button and the SIMULATION badge. It polls the loop's newest snapshot
// and the port's state with a timer (never more than 60 Hz) and derives every label from those
// two and the snapshot's age (LoopStatus); it turns the view's gestures into loop commands, and
// stops the loop when it closes.

#include <QDateTime>
#include <QMainWindow>

#include <functional>
#include <memory>
#include <optional>

#include "LoopPort.h"
#include "LoopStatus.h"
#include "SnapshotScene.h"
#include "microsteer/core/OverlayScene.h"
#include "microsteer/input/Gamepad.h"

class QLabel;
class QTimer;
class QAction;
class QPushButton;
class QDockWidget;
class QMenu;

namespace microsteer::ui {

class VideoView;
class CurrentBars;
class FrameCalibrationControl;
class PlotsPanel;
class ControlPanel;
class TrackingPanel;
class RecordControl;
class SourcePanel;
class CoilsPanel;
class EventLogView;
class GamepadControl;

// Fills the overlay scene for a snapshot (buildSnapshotScene in the app; tests may pass none).
using SceneBuilder =
    std::function<void(const pipeline::LoopSnapshot&, const SceneOptions&, OverlayScene&)>;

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
    QAction* legendAction() const { return legend_action_; }
    QAction* resetRobotAction() const { return reset_robot_action_; }
    FrameCalibrationControl* frameCalibration() const { return frame_calibration_; }
    ControlPanel* controlPanel() const { return control_; }
    TrackingPanel* trackingPanel() const { return tracking_; }
    RecordControl* recordControl() const { return record_; }
    SourcePanel* sourcePanel() const { return source_; }
    CoilsPanel* coilsPanel() const { return coils_; }
    PlotsPanel* plotsPanel() const { return plots_; }
    EventLogView* eventLogView() const { return event_log_; }
    // View > Event log: shows or hides the event log's dock.
    QAction* eventLogAction() const { return event_log_action_; }
    // What every label says now (the last refresh).
    const LoopStatus& status() const { return status_; }
    // Session > Export / Import without the file dialog; false (and the error strip) on error.
    bool exportSettingsTo(const QString& path);
    bool importSettingsFrom(const QString& path);
    // Session > Save snapshot without the dialog: the frame on screen with the overlays that are
    // switched on, at the camera's resolution, as PNG; false (and the error strip) on error.
    bool saveSnapshotTo(const QString& path);
    // Arm as the toolbar does: refused (with the reason on the status bar and in the Control
    // panel) without a robot or a target; returns whether Arm was sent to the loop.
    bool requestArm();
    // Starts polling a gamepad (GamepadControl: stick, Arm, STOP, Disarm), with its status line
    // in the Control panel. Once; the app does it unless --no-gamepad (tests choose).
    void startGamepad(input::GamepadOptions options = {});
    GamepadControl* gamepad() const { return gamepad_; }

  signals:
    void closed();
    // A start failed: the device and its message (main also prints it on the terminal).
    void devicesFailed(const QString& message);

  protected:
    void closeEvent(QCloseEvent* event) override;

  private:
    void buildActions();
    void buildLoopMenu();
    void buildSessionMenu();
    void buildViewMenu();
    void buildToolBar();
    void buildDocks();
    void buildStatusBar();
    void connectViewGestures();
    void applyStatus(bool new_snapshot);
    void showRobot();
    void updateBanner();
    void showMessage(const QString& text, bool is_error);
    void placeBanner();
    void onPortChanged(const PortState& state);
    void onCursor(std::optional<PixelVec> at_px);
    void emergencyStop();
    void noteSelectionOutcome();
    // What Arm would be refused for now, or nothing.
    std::optional<QString> armBlocker() const;
    // Dock layout and geometry into QSettings (on close and on destruction).
    void saveLayout();
    QDockWidget* addPanel(QWidget* panel, const QString& title, const char* name);

    LoopPort& loop_;
    SceneBuilder build_scene_;
    VideoView* view_{nullptr};
    QWidget* stage_{nullptr};
    QTimer* poll_timer_{nullptr};
    std::shared_ptr<const pipeline::LoopSnapshot> shown_;
    SnapshotArrival shown_arrival_{};
    LoopStatus status_;
    std::uint64_t port_revision_{0};
    SceneOptions scene_options_;
    double select_radius_um_{10.0};
    bool estop_latched_{false};  // keeps the STOP banner up until the next Arm
    // Commands sent since the shown snapshot: counted as done for Arm's checks until a frame
    // captured after them shows their effect (the loop drains commands before each frame).
    std::optional<SteadyTime> pending_select_;
    std::optional<SteadyTime> pending_goal_;
    std::optional<SteadyTime> goal_cleared_at_;
    // A failed session action (import, export, recording) stays in the error strip until the
    // next one succeeds.
    QString session_error_;

    QMenu* loop_menu_{nullptr};
    QAction* stop_action_{nullptr};
    QAction* arm_action_{nullptr};
    QAction* disarm_action_{nullptr};
    QAction* clear_goal_action_{nullptr};
    QAction* fit_action_{nullptr};
    QAction* legend_action_{nullptr};
    QAction* reset_robot_action_{nullptr};
    FrameCalibrationControl* frame_calibration_{nullptr};
    QLabel* badge_{nullptr};
    QAction* badge_action_{nullptr};
    QLabel* banner_{nullptr};
    QLabel* fps_label_{nullptr};
    QLabel* cursor_label_{nullptr};
    QLabel* state_label_{nullptr};
    QLabel* gamepad_label_{nullptr};
    QLabel* source_label_{nullptr};
    QLabel* progress_label_{nullptr};
    QPushButton* cancel_button_{nullptr};
    QLabel* coil_status_label_{nullptr};
    QLabel* robot_label_{nullptr};
    CurrentBars* bars_{nullptr};
    PlotsPanel* plots_{nullptr};
    EventLogView* event_log_{nullptr};
    QAction* event_log_action_{nullptr};
    ControlPanel* control_{nullptr};
    TrackingPanel* tracking_{nullptr};
    RecordControl* record_{nullptr};
    SourcePanel* source_{nullptr};
    CoilsPanel* coils_{nullptr};
    GamepadControl* gamepad_{nullptr};
    std::vector<QDockWidget*> docks_;
};

}  // namespace microsteer::ui
