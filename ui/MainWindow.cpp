#include "MainWindow.h"

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QGuiApplication>
#include <QLabel>
#include <QMenuBar>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTimer>
#include <QToolBar>

#include <algorithm>
#include <utility>

#include "CoilsPanel.h"
#include "ControlPanel.h"
#include "CurrentBars.h"
#include "EventLogView.h"
#include "FieldModeBox.h"
#include "FrameCalibrationControl.h"
#include "GamepadControl.h"
#include "LastSession.h"
#include "PlotsPanel.h"
#include "RecordControl.h"
#include "RobotDescription.h"
#include "SessionFile.h"
#include "SourcePanel.h"
#include "TrackingPanel.h"
#include "VideoView.h"
#include "microsteer/pipeline/AnnotatedSnapshot.h"
#include "microsteer/pipeline/OverlayBuilder.h"

namespace microsteer::ui {
namespace {

// The display rarely refreshes faster; polling faster would only burn the GUI thread.
constexpr int kPollPeriod_ms = 16;
// The docks' column beside the video: the video, height-limited for a 5:4 camera in a
// 1400x900 window, keeps all the height and most of the width.
constexpr int kDockColumn_px = 360;
const char* const kStopMessage =
    "EMERGENCY STOP: coils at zero, disarmed. Arm (Ctrl+A) to steer again.";
const char* const kGreyStyle = "color:#7d858f";

QString shortcutHint(const QAction* action) {
    return action->shortcut().isEmpty()
               ? action->text().remove('&')
               : QStringLiteral("%1 (%2)").arg(
                     action->text().remove('&'),
                     action->shortcut().toString(QKeySequence::NativeText));
}

void setTextIfChanged(QLabel* label, const QString& text) {
    if (label->text() != text)
        label->setText(text);
}

void setStyleIfChanged(QWidget* w, const QString& style) {
    if (w->styleSheet() != style)
        w->setStyleSheet(style);
}

// The centre of the window: the video fills it, and a banner floats over its top edge. The
// banner never takes space from the video, so a STOP or an error never moves the picture
// under the cursor.
class VideoStage : public QWidget {
  public:
    VideoStage(VideoView* view, QLabel* banner, QWidget* parent)
        : QWidget(parent), view_(view), banner_(banner) {}
    void place() {
        view_->setGeometry(rect());
        int inset = 0;
        if (banner_->isVisible()) {
            const int h = banner_->heightForWidth(width());
            banner_->setGeometry(0, 0, width(), std::max(h, banner_->sizeHint().height()));
            banner_->raise();
            inset = banner_->height();
        }
        view_->setTopInset(inset);
    }

  protected:
    void resizeEvent(QResizeEvent*) override { place(); }

  private:
    VideoView* view_;
    QLabel* banner_;
};

}  // namespace

MainWindow::MainWindow(LoopPort& loop, SceneBuilder build_scene, QWidget* parent)
    : QMainWindow(parent), loop_(loop), build_scene_(std::move(build_scene)) {
    setWindowTitle(tr("microsteer"));
    setObjectName("MainWindow");
    // 1400x900 where the screen allows; it also fits a 1280x1024 one.
    QSize size(1400, 900);
    if (const QScreen* screen = QGuiApplication::primaryScreen())
        size = size.boundedTo(screen->availableGeometry().size() * 0.96);
    resize(size);

    view_ = new VideoView(this);
    banner_ = new QLabel(this);
    banner_->setObjectName("banner");
    banner_->setWordWrap(true);
    // Over the video: clicks and drags go through to it.
    banner_->setAttribute(Qt::WA_TransparentForMouseEvents);
    banner_->hide();
    auto* stage = new VideoStage(view_, banner_, this);
    view_->setParent(stage);
    banner_->setParent(stage);
    stage_ = stage;
    setCentralWidget(stage);

    buildActions();
    buildToolBar();
    buildDocks();
    buildViewMenu();
    buildStatusBar();
    connectViewGestures();

    QSettings settings;
    view_->setHintVisible(!settings.value("view/hintDismissed", false).toBool());
    restoreGeometry(settings.value("window/geometry").toByteArray());
    restoreState(settings.value("window/state").toByteArray());

    poll_timer_ = new QTimer(this);
    poll_timer_->setTimerType(Qt::PreciseTimer);
    connect(poll_timer_, &QTimer::timeout, this, &MainWindow::refresh);
    poll_timer_->start(kPollPeriod_ms);
    refresh();
}

MainWindow::~MainWindow() {
    saveLayout();
    record_->stop();
    // Whatever way the window goes, the coils end at zero and the loop's threads are joined.
    loop_.stop();
}

void MainWindow::connectViewGestures() {
    connect(view_, &VideoView::robotSelected, this, [this](PixelVec at_px, int) {
        // Aim at the detection itself: the loop picks the particle nearest to it in its
        // newest frame, which is this one even if it moved a little since it was shown.
        loop_.selectRobotAt(at_px,
                            shown_ ? shown_->image_to_lab.toPixels(select_radius_um_) : 30.0);
        pending_select_ = SteadyClock::now();
        // The robot's number comes from the loop once it tracks it (noteSelectionOutcome), so
        // the status bar, the overlay and the Robot panel name the same robot.
        statusBar()->showMessage(tr("Selecting the robot…"), 6000);
    });
    connect(view_, &VideoView::selectionCleared, this, [this] {
        loop_.clearSelection();
        pending_select_.reset();
        statusBar()->showMessage(tr("Selection cleared (no robot under the click)"), 4000);
    });
    connect(view_, &VideoView::targetRequested, this, [this](PixelVec at_px) {
        if (!shown_)
            return;
        const LabVec_um target = shown_->image_to_lab.toLab(at_px);
        loop_.setTarget(target);
        pending_goal_ = SteadyClock::now();
        goal_cleared_at_.reset();
        QString text =
            tr("Target set at (%1, %2) µm").arg(target.x, 0, 'f', 1).arg(target.y, 0, 'f', 1);
        if (!robotSelected(*shown_) && !pending_select_)
            text += tr(" — no robot is selected: left-click the robot to steer it there");
        statusBar()->showMessage(text, 8000);
    });
    connect(view_, &VideoView::pathDrawn, this, [this](std::vector<PixelVec> points_px) {
        if (!shown_)
            return;
        std::vector<LabVec_um> path;
        path.reserve(points_px.size());
        for (const PixelVec& p : points_px)
            path.push_back(shown_->image_to_lab.toLab(p));
        loop_.setPath(std::move(path));
        pending_goal_ = SteadyClock::now();
        goal_cleared_at_.reset();
        QString text = tr("Path set (%1 points drawn)").arg(points_px.size());
        if (!robotSelected(*shown_) && !pending_select_)
            text += tr(" — no robot is selected: left-click the robot to steer it along");
        statusBar()->showMessage(text, 8000);
    });
    connect(view_, &VideoView::goalClearRequested, clear_goal_action_, &QAction::trigger);
    connect(view_, &VideoView::cursorMoved, this, &MainWindow::onCursor);
    connect(view_, &VideoView::userInteracted, this,
            [] { QSettings().setValue("view/hintDismissed", true); });
}

void MainWindow::buildActions() {
    buildLoopMenu();
    buildSessionMenu();
}

void MainWindow::buildLoopMenu() {
    QMenu* loop_menu = loop_menu_ = menuBar()->addMenu(tr("&Loop"));
    stop_action_ = new QAction(tr("Emergency &STOP"), this);
    stop_action_->setShortcut(QKeySequence(Qt::Key_Space));
    // From anywhere in the application, whichever widget has the focus.
    stop_action_->setShortcutContext(Qt::ApplicationShortcut);
    connect(stop_action_, &QAction::triggered, this, &MainWindow::emergencyStop);
    arm_action_ = new QAction(tr("&Arm"), this);
    arm_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_A));
    connect(arm_action_, &QAction::triggered, this, &MainWindow::requestArm);
    disarm_action_ = new QAction(tr("&Disarm"), this);
    disarm_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_D));
    connect(disarm_action_, &QAction::triggered, this, [this] {
        loop_.disarm();
        statusBar()->showMessage(tr("Disarmed: field off"), 4000);
    });
    clear_goal_action_ = new QAction(tr("&Clear target and path"), this);
    clear_goal_action_->setShortcut(QKeySequence(Qt::Key_Delete));
    connect(clear_goal_action_, &QAction::triggered, this, [this] {
        loop_.clearGoal();
        pending_goal_.reset();
        goal_cleared_at_ = SteadyClock::now();
        statusBar()->showMessage(tr("Target and path cleared"), 4000);
    });
    auto* clear_sel = new QAction(tr("Clear &selection"), this);
    clear_sel->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_A));
    connect(clear_sel, &QAction::triggered, this, [this] {
        loop_.clearSelection();
        pending_select_.reset();
    });
    reset_robot_action_ = new QAction(tr("&Reset the simulated robot"), this);
    reset_robot_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R));
    connect(reset_robot_action_, &QAction::triggered, this, [this] {
        if (loop_.resetSimulatedRobot())
            statusBar()->showMessage(tr("The simulated robot is back in the middle of the view "
                                        "(disarmed, selection cleared): left-click it"),
                                     8000);
        else
            statusBar()->showMessage(tr("No simulated world runs: nothing to reset"), 5000);
    });
    auto* quit = new QAction(tr("&Quit"), this);
    quit->setShortcut(QKeySequence::Quit);
    connect(quit, &QAction::triggered, this, &QWidget::close);
    for (QAction* a : {stop_action_, arm_action_, disarm_action_, clear_goal_action_, clear_sel,
                       reset_robot_action_}) {
        a->setToolTip(shortcutHint(a));
        loop_menu->addAction(a);
        addAction(a);
    }
    reset_robot_action_->setToolTip(
        tr("Simulation: put the robot back in the middle of the view (Ctrl+Shift+R)"));
    frame_calibration_ = new FrameCalibrationControl(loop_, this);
    loop_menu->addAction(frame_calibration_->action());
    connect(frame_calibration_, &FrameCalibrationControl::status, this,
            [this](const QString& text, int ms) { statusBar()->showMessage(text, ms); });
    loop_menu->addSeparator();
    loop_menu->addAction(quit);
}

void MainWindow::buildSessionMenu() {
    QMenu* session_menu = menuBar()->addMenu(tr("&Session"));
    auto* export_action = session_menu->addAction(tr("&Export settings…"));
    export_action->setToolTip(tr("Save the session's settings as JSON (the CLI's --config)"));
    connect(export_action, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Export settings"), QStringLiteral("microsteer-settings.json"),
            tr("JSON (*.json)"));
        if (!path.isEmpty())
            exportSettingsTo(path);
    });
    auto* import_action = session_menu->addAction(tr("&Import settings…"));
    import_action->setToolTip(tr("Apply settings from a JSON file (the CLI's --config)"));
    connect(import_action, &QAction::triggered, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Import settings"), QString(),
                                                          tr("JSON (*.json)"));
        if (!path.isEmpty())
            importSettingsFrom(path);
    });
    session_menu->addSeparator();
    auto* snapshot_action = session_menu->addAction(tr("Save &snapshot…"));
    snapshot_action->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S));
    snapshot_action->setToolTip(
        tr("Save the frame on screen with its overlays as PNG, at the camera's resolution "
           "(Ctrl+Shift+S)"));
    addAction(snapshot_action);
    connect(snapshot_action, &QAction::triggered, this, [this] {
        const QString name = QDateTime::currentDateTime().toString(
            QStringLiteral("'microsteer-snapshot-'yyyyMMdd-HHmmss'.png'"));
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Save snapshot"), name, tr("PNG (*.png)"));
        if (!path.isEmpty())
            saveSnapshotTo(path);
    });
}

void MainWindow::buildViewMenu() {
    QMenu* view_menu = menuBar()->addMenu(tr("&View"));
    view_menu->addAction(fit_action_);
    QMenu* overlays = view_menu->addMenu(tr("&Overlays"));
    QSettings settings;
    for (std::size_t i = 0; i < kOverlayLayerCount; ++i) {
        const auto layer = static_cast<OverlayLayer>(i);
        const QString name = QString::fromUtf8(toString(layer));
        auto* toggle = overlays->addAction(name.left(1).toUpper() + name.mid(1));
        toggle->setCheckable(true);
        const bool on = settings.value("overlays/" + name, true).toBool();
        toggle->setChecked(on);
        view_->visibility().set(layer, on);
        if (i < 9) {
            toggle->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_1 + i)));
            addAction(toggle);
        }
        connect(toggle, &QAction::toggled, this, [this, layer, name](bool checked) {
            view_->visibility().set(layer, checked);
            QSettings().setValue("overlays/" + name, checked);
            view_->update();
        });
    }
    legend_action_ = view_menu->addAction(tr("&Legend"));
    legend_action_->setCheckable(true);
    legend_action_->setShortcut(QKeySequence(Qt::Key_L));
    legend_action_->setToolTip(tr("What each overlay colour marks (L)"));
    addAction(legend_action_);
    legend_action_->setChecked(settings.value("view/legend", false).toBool());
    view_->setLegendVisible(legend_action_->isChecked());
    connect(legend_action_, &QAction::toggled, this, [this](bool on) {
        view_->setLegendVisible(on);
        QSettings().setValue("view/legend", on);
    });
    auto* tag = view_menu->addAction(tr("&Tag the simulated robot"));
    tag->setCheckable(true);
    tag->setToolTip(tr("Simulation: write \"robot\" beside the particle the coils steer"));
    tag->setChecked(settings.value("view/tagRobot", true).toBool());
    scene_options_.tag_simulated_robot = tag->isChecked();
    connect(tag, &QAction::toggled, this, [this](bool on) {
        scene_options_.tag_simulated_robot = on;
        QSettings().setValue("view/tagRobot", on);
        applyStatus(true);
    });
    auto* video_only = view_menu->addAction(tr("&Video only"));
    video_only->setCheckable(true);
    video_only->setShortcut(QKeySequence(Qt::Key_F11));
    video_only->setToolTip(tr("Hide every panel, or bring them back (F11)"));
    addAction(video_only);
    connect(video_only, &QAction::toggled, this, [this](bool only) {
        for (QDockWidget* d : docks_)
            d->setVisible(!only);
    });
    view_menu->addAction(event_log_action_);
    addAction(event_log_action_);
    auto* hint = view_menu->addAction(tr("Show the &first-run hint"));
    connect(hint, &QAction::triggered, this, [this] { view_->setHintVisible(true); });
    QMenu* panels = menuBar()->addMenu(tr("&Panels"));
    for (QDockWidget* dock : docks_)
        panels->addAction(dock->toggleViewAction());
}

void MainWindow::buildToolBar() {
    fit_action_ = new QAction(tr("&Fit to window"), this);
    fit_action_->setShortcut(QKeySequence(Qt::Key_F));
    connect(fit_action_, &QAction::triggered, view_, &VideoView::fitToWindow);
    addAction(fit_action_);
    QToolBar* bar = addToolBar(tr("Loop"));
    bar->setObjectName("LoopToolBar");
    bar->setMovable(false);
    auto* stop_button = new QPushButton(tr("STOP  (Space)"), bar);
    stop_button->setObjectName("stopButton");
    stop_button->setToolTip(
        tr("Emergency stop: all coils to zero at once and disarm (Space, "
           "from anywhere in the window)"));
    stop_button->setFocusPolicy(Qt::NoFocus);
    connect(stop_button, &QPushButton::clicked, this, &MainWindow::emergencyStop);
    bar->addWidget(stop_button);
    bar->addSeparator();
    bar->addAction(arm_action_);
    bar->addAction(disarm_action_);
    bar->addAction(clear_goal_action_);
    bar->addAction(fit_action_);
    bar->addSeparator();
    record_ = new RecordControl(loop_, this);
    addAction(record_->action());
    loop_menu_->insertAction(stop_action_, record_->action());
    bar->addAction(record_->action());
    bar->addWidget(record_->rawToggle());  // beside Record: also the raw video (default on)
    bar->addWidget(record_->label());
    connect(record_, &RecordControl::failed, this, [this](const QString& message) {
        session_error_ = message;
        updateBanner();
    });
    connect(record_, &RecordControl::stopped, this, [this](const QString& stem) {
        session_error_.clear();
        statusBar()->showMessage(tr("Recording saved: %1.*").arg(stem), 8000);
    });
    auto* spacer = new QWidget(bar);
    spacer->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    bar->addWidget(spacer);
    badge_ = new QLabel(bar);
    badge_->setObjectName("badge");
    // A toolbar shows or hides its widgets through their actions.
    badge_action_ = bar->addWidget(badge_);
    badge_action_->setVisible(false);
}

QDockWidget* MainWindow::addPanel(QWidget* panel, const QString& title, const char* name) {
    auto* dock = new QDockWidget(title, this);
    dock->setObjectName(name);
    // Scrolls rather than forcing its height on the window (it fits a 1280x1024 screen).
    auto* scroll = new QScrollArea(dock);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setWidget(panel);
    dock->setWidget(scroll);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    docks_.push_back(dock);
    return dock;
}

void MainWindow::buildDocks() {
    robot_label_ = new QLabel(this);
    robot_label_->setObjectName("robotLabel");
    robot_label_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    robot_label_->setMargin(6);
    robot_label_->setTextFormat(Qt::PlainText);
    robot_label_->setWordWrap(true);
    QDockWidget* robot = addPanel(robot_label_, tr("Robot"), "RobotDock");

    control_ = new ControlPanel(loop_, this);
    connect(control_, &ControlPanel::armRequested, arm_action_, &QAction::trigger);
    connect(control_, &ControlPanel::disarmRequested, disarm_action_, &QAction::trigger);
    QDockWidget* control = addPanel(control_, tr("Control"), "ControlDock");
    coils_ = new CoilsPanel(loop_, this);
    bars_ = coils_->bars();
    coil_status_label_ = coils_->statusLabel();
    connect(coils_, &CoilsPanel::stopRequested, this, &MainWindow::emergencyStop);
    QDockWidget* coils = addPanel(coils_, tr("Coils"), "CoilsDock");
    source_ = new SourcePanel(loop_, this);
    QDockWidget* source = addPanel(source_, tr("Source"), "SourceDock");
    tracking_ = new TrackingPanel(loop_, this);
    QDockWidget* tracking = addPanel(tracking_, tr("Tracking"), "TrackingDock");
    // Control is used while steering; the devices and the detector once per session: one
    // place for all four keeps the column short.
    tabifyDockWidget(control, coils);
    tabifyDockWidget(coils, source);
    tabifyDockWidget(source, tracking);
    control->raise();

    plots_ = new PlotsPanel(this);
    auto* plots = new QDockWidget(tr("Plots"), this);
    plots->setObjectName("PlotsDock");
    plots->setWidget(plots_);
    addDockWidget(Qt::RightDockWidgetArea, plots);
    docks_.push_back(plots);
    resizeDocks({robot, control, plots}, {150, 420, 260}, Qt::Vertical);

    // Below the video, hidden until View > Event log; not among docks_ (Video only and the
    // Panels menu), so it shows only when asked for.
    event_log_ = new EventLogView(loop_.eventLog(), this);
    auto* events = new QDockWidget(tr("Event log"), this);
    events->setObjectName("EventLogDock");
    events->setWidget(event_log_);
    addDockWidget(Qt::BottomDockWidgetArea, events);
    events->hide();
    event_log_action_ = events->toggleViewAction();
    event_log_action_->setText(tr("&Event log"));
    event_log_action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_E));
    event_log_action_->setToolTip(
        tr("Every connect, arm, disarm, fault, limit hit and stop of the devices (Ctrl+E)"));
    resizeDocks({robot}, {kDockColumn_px}, Qt::Horizontal);
}

void MainWindow::buildStatusBar() {
    source_label_ = new QLabel(this);
    source_label_->setObjectName("sourceLabel");
    progress_label_ = new QLabel(this);
    progress_label_->setObjectName("progressLabel");
    cancel_button_ = new QPushButton(tr("Cancel"), this);
    cancel_button_->setObjectName("cancelButton");
    cancel_button_->setToolTip(
        tr("Stop waiting for the device: nothing starts on it, and it is closed when it answers"));
    cancel_button_->setFocusPolicy(Qt::NoFocus);
    cancel_button_->hide();
    connect(cancel_button_, &QPushButton::clicked, this, [this] {
        loop_.cancelRestart();
        statusBar()->showMessage(tr("Cancelled: nothing started"), 6000);
    });
    fps_label_ = new QLabel(this);
    fps_label_->setObjectName("fpsLabel");
    cursor_label_ = new QLabel(this);
    cursor_label_->setMinimumWidth(240);
    state_label_ = new QLabel(this);
    state_label_->setObjectName("stateLabel");
    statusBar()->addWidget(source_label_);
    statusBar()->addWidget(progress_label_);
    statusBar()->addWidget(cancel_button_);
    statusBar()->addPermanentWidget(cursor_label_);
    statusBar()->addPermanentWidget(state_label_);
    statusBar()->addPermanentWidget(fps_label_);
}

void MainWindow::refresh() {
    std::shared_ptr<const pipeline::LoopSnapshot> snapshot = loop_.latestSnapshot();
    const bool new_snapshot = snapshot && snapshot != shown_;
    if (new_snapshot) {
        shown_ = std::move(snapshot);
        shown_arrival_ = {SteadyClock::now(), QTime::currentTime().toString("HH:mm:ss")};
        noteSelectionOutcome();
        frame_calibration_->watch(shown_.get());
        if (pending_goal_ && shown_->telemetry.frame_time > *pending_goal_)
            pending_goal_.reset();
        if (goal_cleared_at_ && shown_->telemetry.frame_time > *goal_cleared_at_)
            goal_cleared_at_.reset();
    }
    event_log_->poll();
    const PortState port = loop_.state();
    if (port.revision != port_revision_) {
        port_revision_ = port.revision;
        onPortChanged(port);
    }
    const Liveness before = status_.liveness;
    const std::optional<std::string> hud_before = status_.hud_status;
    status_ = describeLoop(port, shown_.get(), shown_arrival_, SteadyClock::now());
    const bool redraw =
        new_snapshot || status_.liveness != before || status_.hud_status != hud_before;
    applyStatus(redraw);
    if (new_snapshot && (status_.live || status_.liveness == Liveness::Ended))
        plots_->addSample(shown_->telemetry);
}

void MainWindow::noteSelectionOutcome() {
    if (!pending_select_ || shown_->telemetry.frame_time <= *pending_select_)
        return;
    // The robot's number is its particle's: the particle list follows the robot within one
    // full detection (0.1 s). Wait for it, so the status bar names the robot as the overlay does.
    constexpr std::chrono::seconds kNumberWait{1};
    if (robotSelected(*shown_) && !pipeline::robotParticleId(*shown_) &&
        SteadyClock::now() - *pending_select_ < kNumberWait)
        return;
    pending_select_.reset();
    if (robotSelected(*shown_))
        statusBar()->showMessage(tr("Selected %1 — now right-click a target or right-drag a "
                                    "path, then Arm (Ctrl+A)")
                                     .arg(QString::fromStdString(pipeline::robotLabel(*shown_))),
                                 8000);
    else
        statusBar()->showMessage(tr("No robot there: left-click on a detected particle (a "
                                    "blue ring) to select it"),
                                 6000);
}

void MainWindow::onPortChanged(const PortState& port) {
    source_->setBusy(port.busy.has_value() && !port.busy->abandoned);
    coils_->setBusy(port.busy.has_value() && !port.busy->abandoned);
    if (port.loop == PortState::Loop::Running && !port.busy) {
        session_error_.clear();
        // The start may have estimated detector settings for the new source: show them.
        tracking_->setSettings(loop_.settings().tracking);
        statusBar()->showMessage(tr("Loop running on %1 with the coils %2")
                                     .arg(QString::fromStdString(port.source_spec),
                                          QString::fromStdString(port.coil_spec)),
                                 6000);
    } else if (port.loop == PortState::Loop::Failed && port.failure && !port.busy) {
        const LoopStatus now = describeLoop(port, shown_.get(), shown_arrival_, SteadyClock::now());
        emit devicesFailed(now.error);
    } else if (port.loop == PortState::Loop::Stopped && !port.busy && !port.cancelled) {
        statusBar()->showMessage(tr("Loop stopped: coils at zero. Start (Source panel) runs it "
                                    "again."),
                                 8000);
    }
}

void MainWindow::applyStatus(bool redraw) {
    const LoopStatus& st = status_;
    if (redraw && shown_) {
        OverlayScene scene;
        SceneOptions options = scene_options_;
        options.hud.replaces_measurements = st.hud_status;
        if (build_scene_)
            build_scene_(*shown_, options, scene);
        view_->setSelectRadius_px(shown_->image_to_lab.toPixels(select_radius_um_));
        view_->show(shown_, std::move(scene));
    }
    view_->setPlaceholder(st.view_placeholder);
    badge_action_->setVisible(st.simulation_badge);
    if (st.simulation_badge) {
        setTextIfChanged(badge_, tr("SIMULATION"));
        badge_->setToolTip(
            tr("Frames come from the simulated microscope and/or the field from "
               "simulated coils: nothing physical moves"));
    }
    reset_robot_action_->setEnabled(st.simulation_badge);
    setTextIfChanged(fps_label_, st.fps_text);
    fps_label_->setToolTip(st.fps_tooltip);
    setStyleIfChanged(fps_label_, st.live ? QString() : QString(kGreyStyle));
    setTextIfChanged(state_label_, st.state_text);
    setStyleIfChanged(state_label_, !st.live ? QString(kGreyStyle)
                                    : st.state_armed
                                        ? QStringLiteral("color:#ff9f43;font-weight:bold")
                                        : QStringLiteral("color:#9aa3ad"));
    setTextIfChanged(progress_label_, st.progress_text);
    cancel_button_->setVisible(st.cancellable);
    setTextIfChanged(coil_status_label_, st.coil_text);
    setStyleIfChanged(coil_status_label_, st.live ? QString() : QString(kGreyStyle));
    coils_->showConnection(st.coils_line);
    source_->showStatus(st.source_line);
    const bool current = shown_ && (st.live || st.liveness == Liveness::Stalled);
    setTextIfChanged(source_label_,
                     current ? QString::fromStdString(shown_->source_description) : QString());
    if (current) {
        source_->showSourceDescription(shown_->source_description);
        bars_->setCurrents(shown_->coils.commanded_A, shown_->coils.measured_A);
    } else {
        bars_->setCurrents({}, {});
    }
    const bool arming = current && shown_->telemetry.field_off_reason == FieldOffReason::Arming;
    control_->showReadiness(armBlocker().value_or(
        arming ? tr("Arming: the field stays off until the coils confirm.")
        : current && shown_->telemetry.armed ? tr("Armed: the field follows the controller.")
                                             : tr("Ready to arm (Ctrl+A).")));
    showRobot();
    updateBanner();
}

void MainWindow::showRobot() {
    const QString text = shown_ ? describeRobot(*shown_, status_) : describeNoRobot(status_);
    setTextIfChanged(robot_label_, text);
    setStyleIfChanged(robot_label_, status_.live ? QString() : QString(kGreyStyle));
}

std::optional<QString> MainWindow::armBlocker() const {
    const bool current = shown_ && (status_.live || status_.liveness == Liveness::Stalled);
    if (!current)
        return tr("Cannot arm: no loop is running (%1). Press Start in the Source panel.")
            .arg(status_.fps_text);
    // Manual, rolling and scripted fields need no robot: they apply what they are told.
    const pipeline::FieldMode field_mode = control_->fieldModes().settings().mode;
    if (field_mode == pipeline::FieldMode::Scripted && !control_->fieldModes().hasScript())
        return tr("Cannot arm: no script. Open one in the Control panel first.");
    if (!pipeline::steersARobot(field_mode))
        return std::nullopt;
    if (!robotSelected(*shown_) && !pending_select_)
        return tr("Cannot arm: no robot is selected. Left-click the robot in the video first.");
    const bool has_goal =
        (shown_->goal_um.has_value() && !goal_cleared_at_) || pending_goal_.has_value();
    if (!has_goal)
        return tr(
            "Cannot arm: no target. Right-click a target or right-drag a path in the video "
            "first.");
    return std::nullopt;
}

bool MainWindow::requestArm() {
    if (const std::optional<QString> blocker = armBlocker()) {
        // The field stays off; the Control panel shows the same line (applyStatus).
        statusBar()->showMessage(*blocker, 8000);
        control_->showReadiness(*blocker);
        return false;
    }
    loop_.arm();
    estop_latched_ = false;
    statusBar()->showMessage(tr("Arm sent: the field follows the controller once the coils "
                                "confirm"),
                             4000);
    updateBanner();
    return true;
}

void MainWindow::startGamepad(input::GamepadOptions options) {
    if (gamepad_)
        return;
    gamepad_ = new GamepadControl(control_->fieldModes(),
                                  {arm_action_, disarm_action_, stop_action_}, this, options);
    // Both lines: the status bar's is always in sight, the Control panel's (which may be
    // scrolled away) says what the stick does.
    gamepad_label_ = new QLabel(this);
    gamepad_label_->setObjectName("gamepadLabel");
    gamepad_label_->setToolTip(GamepadControl::mapping());
    statusBar()->insertPermanentWidget(0, gamepad_label_);
    const auto show = [this](const QString& status_text, const QString& device_text) {
        control_->showGamepad(status_text, GamepadControl::mapping());
        setTextIfChanged(gamepad_label_, device_text);
    };
    connect(gamepad_, &GamepadControl::statusChanged, this, show);
    show(gamepad_->statusText(), gamepad_->deviceText());
}

void MainWindow::updateBanner() {
    const bool current =
        shown_ && status_.liveness != Liveness::Stopped && status_.liveness != Liveness::Failed &&
        status_.liveness != Liveness::NothingRuns && status_.liveness != Liveness::Opening;
    if (!status_.error.isEmpty()) {
        showMessage(status_.error, true);
    } else if (estop_latched_) {
        showMessage(kStopMessage, true);
    } else if (current && !shown_->message.empty()) {
        showMessage(QString::fromStdString(shown_->message), true);
    } else if (current && shown_->coils.fault_flags != 0) {
        showMessage(tr("Amplifier fault (%1): the coils are at zero. Check the amplifier and "
                       "its cable, then Arm (Ctrl+A) to continue.")
                        .arg(describeFaults(shown_->coils.fault_flags)),
                    true);
    } else if (!session_error_.isEmpty()) {
        showMessage(session_error_, true);
    } else {
        showMessage({}, false);
    }
}

void MainWindow::showMessage(const QString& text, bool is_error) {
    const bool was_visible = banner_->isVisible();
    if (text.isEmpty()) {
        if (was_visible) {
            banner_->hide();
            static_cast<VideoStage*>(stage_)->place();
        }
        return;
    }
    setTextIfChanged(banner_, text);
    setStyleIfChanged(banner_, is_error ? "background:rgba(110,28,28,225);color:#ffe3e3;"
                                          "padding:6px 10px;font-weight:bold"
                                        : "background:rgba(43,58,74,225);color:#e6eef7;"
                                          "padding:6px 10px");
    if (!was_visible)
        banner_->show();
    static_cast<VideoStage*>(stage_)->place();
}

bool MainWindow::exportSettingsTo(const QString& path) {
    if (auto done = exportSettings(loop_, path); !done) {
        session_error_ = tr("Export failed: %1").arg(QString::fromStdString(done.error().message));
        updateBanner();
        return false;
    }
    session_error_.clear();
    updateBanner();
    statusBar()->showMessage(tr("Settings exported to %1").arg(path), 5000);
    return true;
}

bool MainWindow::saveSnapshotTo(const QString& path) {
    // What is on screen, not a newer frame the poll timer has not shown yet.
    const std::shared_ptr<const pipeline::LoopSnapshot> snapshot =
        shown_ ? shown_ : loop_.latestSnapshot();
    const Result<void> saved =
        snapshot
            ? pipeline::saveAnnotatedSnapshotPng(*snapshot, path.toStdString(), view_->visibility())
            : Result<void>(
                  makeError(ErrorCategory::Fatal, "no frame to save yet: start a source first"));
    if (!saved) {
        session_error_ =
            tr("Snapshot not saved: %1").arg(QString::fromStdString(saved.error().message));
        updateBanner();
        return false;
    }
    session_error_.clear();
    updateBanner();
    statusBar()->showMessage(tr("Snapshot saved to %1").arg(path), 5000);
    return true;
}

bool MainWindow::importSettingsFrom(const QString& path) {
    auto done = importSettings(loop_, path);
    if (!done) {
        session_error_ = tr("Import of %1 failed, nothing changed: %2")
                             .arg(path, QString::fromStdString(done.error().message));
        updateBanner();
        return false;
    }
    session_error_.clear();
    updateBanner();
    control_->setSettings(done->settings.control);
    control_->fieldModes().setSettings(done->settings.field);
    tracking_->setSettings(done->settings.tracking);
    source_->setSettings(done->settings);
    coils_->setSettings(done->settings.coils);
    statusBar()->showMessage(done->restarted ? tr("Settings imported; the loop restarts with "
                                                  "the new devices")
                                             : tr("Settings imported and applied"),
                             5000);
    return true;
}

void MainWindow::onCursor(std::optional<PixelVec> at_px) {
    if (!at_px || !shown_) {
        cursor_label_->clear();
        return;
    }
    const LabVec_um um = shown_->image_to_lab.toLab(*at_px);
    cursor_label_->setText(tr("x %1 y %2 px · (%3, %4) µm")
                               .arg(at_px->x, 0, 'f', 1)
                               .arg(at_px->y, 0, 'f', 1)
                               .arg(um.x, 0, 'f', 1)
                               .arg(um.y, 0, 'f', 1));
}

void MainWindow::emergencyStop() {
    loop_.emergencyStop();
    view_->cancelDrawing();
    estop_latched_ = true;
    updateBanner();
    statusBar()->showMessage(tr("Emergency stop"), 8000);
}

void MainWindow::saveLayout() {
    QSettings settings;
    settings.setValue("window/geometry", saveGeometry());
    settings.setValue("window/state", saveState());
    rememberSession(loop_.settings());
}

void MainWindow::closeEvent(QCloseEvent* event) {
    poll_timer_->stop();
    saveLayout();
    record_->stop();
    loop_.stop();
    emit closed();
    event->accept();
}

}  // namespace microsteer::ui
