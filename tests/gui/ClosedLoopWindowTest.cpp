// The window on the real closed loop with the simulated microscope: a session driven through
// the GUI (select, target, arm) arrives; the overlays are where they should be on a grabbed
// image; a drawn path gets the configured node spacing; Space zeroes the coils within a loop
// cycle; closing leaves no thread and zero current.
#include <QAction>
#include <QClipboard>
#include <QDir>
#include <QFile>
#include <QMenuBar>
#include <QMouseEvent>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTableView>
#include <QtTest>

#include <opencv2/core/utility.hpp>

#include <cmath>
#include <memory>
#include <mutex>

#include "ClosedLoopPort.h"
#include "EventLogView.h"
#include "FakeLoop.h"
#include "MainWindow.h"
#include "ScreenshotPath.h"
#include "SnapshotScene.h"
#include "Theme.h"
#include "VideoView.h"

using namespace microsteer;
using namespace microsteer::ui;

namespace {

// Threads of this process, without Qt's global pool ("Thread (pooled)": started by image
// scaling on demand, they expire by themselves and are not the loop's).
int threadCount() {
    int n = 0;
    for (const QString& t : QDir("/proc/self/task").entryList(QDir::Dirs | QDir::NoDotAndDotDot)) {
        QFile comm("/proc/self/task/" + t + "/comm");
        if (comm.open(QIODevice::ReadOnly) && !comm.readAll().startsWith("Thread (pooled)")) {
            ++n;
        }
    }
    return n;
}

void sendMouse(QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button,
               Qt::MouseButtons buttons) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &e);
}

bool near(QRgb a, OverlayColor b, int tolerance) {
    return std::abs(qRed(a) - b.r) <= tolerance && std::abs(qGreen(a) - b.g) <= tolerance &&
           std::abs(qBlue(a) - b.b) <= tolerance;
}

// Forwards to the simulated coils and remembers the last thing the loop asked of them, so the
// test can see the coils' final state after the loop (which owns the driver) is gone.
struct CoilLog {
    std::mutex mutex;
    CoilCurrents_A last_applied_A{};
    bool safe_stopped_after_last_apply{false};
    int applies{0};
};

class LoggingCoils : public coils::CoilDriver {
  public:
    LoggingCoils(std::unique_ptr<coils::CoilDriver> inner, std::shared_ptr<CoilLog> log)
        : inner_(std::move(inner)), log_(std::move(log)) {}
    void requestArm() override { inner_->requestArm(); }
    coils::ArmProgress armProgress() const override { return inner_->armProgress(); }
    Result<void> apply(const CoilCurrents_A& currents_A) override {
        Result<void> r = inner_->apply(currents_A);
        if (r) {
            std::lock_guard lock(log_->mutex);
            log_->last_applied_A = currents_A;
            log_->safe_stopped_after_last_apply = false;
            ++log_->applies;
        }
        return r;
    }
    void safeStop() noexcept override {
        inner_->safeStop();
        std::lock_guard lock(log_->mutex);
        log_->safe_stopped_after_last_apply = true;
    }
    coils::CoilStatus status() const override { return inner_->status(); }
    std::string describe() const override { return inner_->describe(); }

  private:
    std::unique_ptr<coils::CoilDriver> inner_;
    std::shared_ptr<CoilLog> log_;
};

// Node spacing chosen unlike the default (8 µm), so the test sees the setting take effect.
constexpr double kNodeSpacing_um = 12.0;

pipeline::PipelineSettings testSettings() {
    pipeline::PipelineSettings s;
    s.simulation.seed = 7;
    s.simulation.offset_deg = 70.0;  // a large hidden offset: steering must estimate it
    // As fast as the CPU allows: simulated time runs ahead of the wall clock.
    s.simulation.realtime = false;
    s.control.node_spacing_um = kNodeSpacing_um;
    return s;
}

}  // namespace

class ClosedLoopWindowTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        applyInstrumentTheme(*qApp);  // as the app looks (the user guide's session picture)
        // The default layout, whatever an earlier run of a GUI test left in the test settings.
        QSettings().clear();
        // Let Qt start whatever threads it starts for a shown window, then count them.
        test::FakeLoop fake;
        fake.snapshot = test::makeSnapshot({{10, 10}});
        {
            MainWindow w(fake, buildSnapshotScene);
            w.show();
            QVERIFY(QTest::qWaitForWindowExposed(&w));
            w.refresh();
            QTest::qWait(100);
        }
        // OpenCV starts its worker pool at the first parallel call and keeps it: start it now
        // so that the baseline holds it.
        cv::parallel_for_(cv::Range(0, 64), [](const cv::Range&) {});
        baseline_threads_ = threadCount();
    }

    void init() {
        auto devices = pipeline::openDevices(testSettings());
        QVERIFY2(devices.ok(), devices.ok() ? "" : devices.error().message.c_str());
        coil_log_ = std::make_shared<CoilLog>();
        devices.value().coils =
            std::make_unique<LoggingCoils>(std::move(devices.value().coils), coil_log_);
        port_ = ClosedLoopPort::start(std::move(devices.value()), testSettings());
        window_ = std::make_unique<MainWindow>(*port_, buildSnapshotScene);
        window_->resize(1300, 900);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        QTRY_VERIFY_WITH_TIMEOUT(
            view()->snapshot() != nullptr && !view()->snapshot()->particles.empty(), 10000);
        view()->fitToWindow();
    }

    // The view as it paints with one overlay layer switched on, the others off.
    QImage grabWithOnly(OverlayLayer layer) {
        const OverlayVisibility saved = view()->visibility();
        for (std::size_t i = 0; i < kOverlayLayerCount; ++i)
            view()->visibility().set(static_cast<OverlayLayer>(i), false);
        view()->visibility().set(layer, true);
        const QImage picture = view()->grab().toImage();
        view()->visibility() = saved;
        return picture;
    }

    void cleanup() {
        window_.reset();
        port_.reset();
    }

    void sessionThroughTheGuiArrives() {
        selectTheRobot();
        // Target 30 µm to the right of the robot, lab frame.
        const pipeline::LoopSnapshot& s = *view()->snapshot();
        const LabVec_um target_um = s.telemetry.robot_um + LabVec_um{30.0, 0.0};
        const QPointF at = view()->transform().toWidget(s.image_to_lab.toPixels(target_um));
        sendMouse(view(), QEvent::MouseButtonPress, at, Qt::RightButton, Qt::RightButton);
        sendMouse(view(), QEvent::MouseButtonRelease, at, Qt::RightButton, Qt::NoButton);
        QTest::keyClick(window_.get(), Qt::Key_A, Qt::ControlModifier);  // Arm
        QTRY_VERIFY_WITH_TIMEOUT(view()->snapshot()->telemetry.armed, 5000);
        // Arrived: within the controller's arrival threshold (4 µm default) of the target. The
        // clicked point maps back to the target within one pixel (0.345 µm).
        const double threshold_um = port_->settings().control.arrival_threshold_um + 0.5;
        QTRY_VERIFY_WITH_TIMEOUT(
            view()->snapshot()->telemetry.track_state == RobotTrackState::Tracking &&
                (view()->snapshot()->telemetry.robot_um - target_um).norm() < threshold_um,
            40000);

        // Overlays on a grabbed image: the target cross at the target, the selection ring
        // around the robot, in the colours the scene gives them.
        window_->refresh();
        // Kept as a test artifact (the user guide's session screenshot comes from here).
        window_->grab().save(test::screenshotPath("session.png"));
        // Each overlay is checked in a picture that shows it alone: at the target the robot's
        // ring, trail and arrows lie on top of the cross, and where exactly depends on where
        // the robot happens to be when the picture is taken.
        const QImage target_only = grabWithOnly(OverlayLayer::Target);
        const QImage selection_only = grabWithOnly(OverlayLayer::Selection);
        const OverlayScene& scene = view()->scene();
        const pipeline::LoopSnapshot& now = *view()->snapshot();
        bool saw_target = false;
        for (const OverlayMarker& m : scene.markers) {
            if (m.layer != OverlayLayer::Target)
                continue;
            const QPointF c = view()->transform().toWidget(m.at_px);
            QVERIFY((s.image_to_lab.toLab(m.at_px) - target_um).norm() < 0.5);
            // Along the horizontal arm, 3 and 4 px from the centre, on both sides. The pixel
            // sampled is the one whose area holds the centre (Qt's pixel (i, j) covers
            // [i, i+1) x [j, j+1)), so the arm covers it fully wherever the target falls within
            // a pixel; rounding instead picked the half-covered neighbour when the target sat
            // near a pixel's edge, and the antialiased blend failed the colour test now and then.
            const QPoint centre_pixel(static_cast<int>(std::floor(c.x())),
                                      static_cast<int>(std::floor(c.y())));
            int hits = 0;
            for (int dx : {-4, -3, 3, 4}) {
                hits += near(target_only.pixel(centre_pixel + QPoint(dx, 0)), m.color, 60) ? 1 : 0;
            }
            QVERIFY2(hits == 4, "target marker drawn at the target");
            saw_target = true;
        }
        QVERIFY(saw_target);
        bool saw_selection = false;
        for (const OverlayCircle& c : scene.circles) {
            if (c.layer != OverlayLayer::Selection)
                continue;
            QVERIFY(std::hypot(c.center_px.x - now.telemetry.robot_px.x,
                               c.center_px.y - now.telemetry.robot_px.y) < 2.0);
            const QPointF centre = view()->transform().toWidget(c.center_px);
            const double r = std::max(2.5, c.radius_px * view()->transform().scale());
            int hits = 0;
            for (int k = 0; k < 16; ++k) {
                const double a = k * 2.0 * M_PI / 16.0;
                const QPoint p = (centre + QPointF(r * std::cos(a), r * std::sin(a))).toPoint();
                hits += near(selection_only.pixel(p), c.color, 70) ? 1 : 0;
            }
            // Nearly all of the ring (a sample may fall between two antialiased pixels).
            QVERIFY2(hits >= 14, "selection ring drawn around the robot");
            saw_selection = true;
        }
        QVERIFY(saw_selection);
    }

    void drawnPathHasTheConfiguredNodeSpacing() {
        const pipeline::LoopSnapshot& s = *view()->snapshot();
        const auto widgetAt = [&](LabVec_um p) {
            return view()->transform().toWidget(s.image_to_lab.toPixels(p));
        };
        const LabVec_um start{60.0, 60.0};
        sendMouse(view(), QEvent::MouseButtonPress, widgetAt(start), Qt::RightButton,
                  Qt::RightButton);
        for (int i = 1; i <= 40; ++i) {
            sendMouse(view(), QEvent::MouseMove, widgetAt(start + LabVec_um{3.0 * i, 1.5 * i}),
                      Qt::NoButton, Qt::RightButton);
        }
        sendMouse(view(), QEvent::MouseButtonRelease, widgetAt(start + LabVec_um{120.0, 60.0}),
                  Qt::RightButton, Qt::NoButton);
        QTRY_VERIFY_WITH_TIMEOUT(view()->snapshot()->path_nodes_um.size() >= 5, 5000);
        const auto nodes = view()->snapshot()->path_nodes_um;
        // Every gap but the last is the node spacing; resampling along a smoothed straight
        // line keeps it within 10 %.
        for (std::size_t i = 1; i + 1 < nodes.size(); ++i) {
            const double gap = (nodes[i] - nodes[i - 1]).norm();
            QVERIFY2(std::abs(gap - kNodeSpacing_um) < 0.1 * kNodeSpacing_um,
                     qPrintable(QString("gap %1 at node %2").arg(gap).arg(i)));
        }
        QVERIFY((nodes.back() - (start + LabVec_um{120.0, 60.0})).norm() < kNodeSpacing_um);
    }

    void spaceZeroesTheCoilsWithinOneCycle() {
        selectTheRobot();
        const pipeline::LoopSnapshot& s = *view()->snapshot();
        const LabVec_um target_um = s.telemetry.robot_um + LabVec_um{-40.0, 20.0};
        port_->setTarget(target_um);
        // Sent past the window: Arm is accepted once the window sees the goal.
        QTRY_VERIFY_WITH_TIMEOUT(port_->latestSnapshot()->goal_um.has_value(), 5000);
        window_->refresh();
        QVERIFY(window_->requestArm());
        // Wait for a non-zero command, so that the stop has something to zero.
        QTRY_VERIFY_WITH_TIMEOUT(port_->latestSnapshot()->telemetry.field_on, 10000);
        QWidget* elsewhere = window_->findChild<QWidget*>("robotLabel");
        QTest::keyClick(elsewhere, Qt::Key_Space);
        const std::uint64_t at_stop = port_->latestSnapshot()->telemetry.frame_sequence;
        // One loop cycle: the next processed frame (the stop itself acted on the driver
        // already, from this thread) shows zero current and disarmed.
        QTRY_VERIFY_WITH_TIMEOUT(port_->latestSnapshot()->telemetry.frame_sequence > at_stop + 1,
                                 2000);
        const auto after = port_->latestSnapshot();
        for (double a : after->coils.commanded_A)
            QCOMPARE(a, 0.0);
        QVERIFY(!after->coils.armed);
        QVERIFY(!after->telemetry.armed);
        QVERIFY(!after->telemetry.field_on);
    }

    // Issue 14.6: View > Event log after an arm shows the arm under the coils' label, newest
    // at the bottom, and Copy puts the rows on the clipboard.
    void eventLogShowsTheArm() {
        QVERIFY(window_->eventLogAction() != nullptr);
        QVERIFY(window_->eventLogView() != nullptr);
        QVERIFY(!window_->eventLogView()->isVisible());  // hidden until asked for
        selectTheRobot();
        const pipeline::LoopSnapshot& s = *view()->snapshot();
        const LabVec_um target_um = s.telemetry.robot_um + LabVec_um{30.0, 0.0};
        const QPointF at = view()->transform().toWidget(s.image_to_lab.toPixels(target_um));
        sendMouse(view(), QEvent::MouseButtonPress, at, Qt::RightButton, Qt::RightButton);
        sendMouse(view(), QEvent::MouseButtonRelease, at, Qt::RightButton, Qt::NoButton);
        QTest::keyClick(window_.get(), Qt::Key_A, Qt::ControlModifier);  // Arm
        QTRY_VERIFY_WITH_TIMEOUT(view()->snapshot()->telemetry.armed, 5000);

        // View > Event log, as the menu does it.
        QMenu* view_menu = nullptr;
        for (QAction* a : window_->menuBar()->actions()) {
            if (a->text().remove('&') == "View")
                view_menu = a->menu();
        }
        QVERIFY(view_menu != nullptr);
        QVERIFY(view_menu->actions().contains(window_->eventLogAction()));
        window_->eventLogAction()->trigger();
        EventLogView* log = window_->eventLogView();
        QTRY_VERIFY_WITH_TIMEOUT(log->isVisible(), 2000);
        const auto hasArm = [&] {
            window_->refresh();
            return log->textOf(false).contains("coils: sim\tarm\tarmed");
        };
        QTRY_VERIFY_WITH_TIMEOUT(hasArm(), 5000);
        const QString text = log->textOf(false);
        QVERIFY2(text.contains("source: sim\topen"), qPrintable(text));
        QVERIFY2(text.contains("coils: sim\tconnect"), qPrintable(text));
        // Newest at the bottom: the connect comes before the arm.
        QVERIFY(text.indexOf("\tconnect\t") < text.indexOf("\tarm\t"));
        // The table shows it too, in its last rows (it follows the newest event).
        const QAbstractItemModel* model = log->table()->model();
        bool arm_in_table = false;
        for (int r = 0; r < model->rowCount(); ++r) {
            arm_in_table = arm_in_table || (model->index(r, 4).data().toString() == "arm" &&
                                            model->index(r, 3).data().toString() == "coils: sim");
        }
        QVERIFY(arm_in_table);
        auto* copy = log->findChild<QPushButton*>("eventLogCopy");
        QVERIFY(copy != nullptr);
        copy->click();
        QVERIFY2(QApplication::clipboard()->text().contains("coils: sim\tarm\tarmed"),
                 qPrintable(QApplication::clipboard()->text()));
        window_->grab().save(test::screenshotPath("event-log.png"));
    }

    void closingStopsEveryThreadAndZeroesTheCoils() {
        QVERIFY(threadCount() > baseline_threads_);  // the loop's threads are running
        // Current flowing when the window closes.
        selectTheRobot();
        port_->setTarget(view()->snapshot()->telemetry.robot_um + LabVec_um{50.0, 0.0});
        QTRY_VERIFY_WITH_TIMEOUT(port_->latestSnapshot()->goal_um.has_value(), 5000);
        window_->refresh();
        QVERIFY(window_->requestArm());
        QTRY_VERIFY_WITH_TIMEOUT(port_->latestSnapshot()->telemetry.field_on, 10000);
        {
            std::lock_guard lock(coil_log_->mutex);
            QVERIFY(coil_log_->applies > 0);
            QVERIFY(!coil_log_->safe_stopped_after_last_apply);
        }
        window_->close();
        QVERIFY(port_->loop() != nullptr);
        QVERIFY(!port_->loop()->running());
        // The loop's threads are gone; the port's idle device worker ends with the port.
        QTRY_COMPARE_WITH_TIMEOUT(threadCount(), baseline_threads_ + 1, 2000);
        {
            // The last thing the coils were told: stop (zero and disarm), after every apply.
            std::lock_guard lock(coil_log_->mutex);
            QVERIFY(coil_log_->safe_stopped_after_last_apply);
        }
        window_.reset();
        port_.reset();
        QTRY_COMPARE_WITH_TIMEOUT(threadCount(), baseline_threads_, 2000);
    }

  private:
    VideoView* view() const { return window_->videoView(); }

    void selectTheRobot() {
        // The simulated robot is particle 0 of the ground truth; click where it is drawn.
        for (int attempt = 0; attempt < 5; ++attempt) {
            window_->refresh();
            const pipeline::LoopSnapshot& s = *view()->snapshot();
            QVERIFY(s.frame->ground_truth.has_value());
            const ParticleTruth& robot = s.frame->ground_truth->particles.at(0);
            QCOMPARE(robot.kind, ParticleKind::Robot);
            const QPointF at =
                view()->transform().toWidget(s.image_to_lab.toPixels(robot.position_um));
            QTest::mouseClick(view(), Qt::LeftButton, {}, at.toPoint());
            QTest::qWait(200);
            window_->refresh();
            const auto& t = view()->snapshot()->telemetry;
            if (t.track_state == RobotTrackState::Tracking) {
                const auto truth = view()->snapshot()->frame->ground_truth->particles.at(0);
                // Tracking the robot, not a distractor: within a bead radius of the truth.
                QVERIFY((t.robot_um - truth.position_um).norm() < 2.5);
                return;
            }
        }
        QFAIL("the robot could not be selected by clicking it");
    }

    int baseline_threads_{0};
    std::shared_ptr<CoilLog> coil_log_;
    std::unique_ptr<ClosedLoopPort> port_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(ClosedLoopWindowTest)
#include "ClosedLoopWindowTest.moc"
