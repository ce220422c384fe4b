// The Control and Tracking docks on a fake loop: each edit reaches the loop's settings, the
// fields the panels do not show are kept, the docks' Arm button arms, and Session export /
// import round-trips the settings (errors name the key in the error strip), and Session > Save
// snapshot writes the frame at the camera's resolution.
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "ControlPanel.h"
#include "FakeLoop.h"
#include "MainWindow.h"
#include "TrackingPanel.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

class PanelsTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void init() {
        loop_ = std::make_unique<FakeLoop>();
        loop_->snapshot = makeSnapshot({{100.0, 120.0}});
        // A value no panel shows, so the test sees it is carried through an edit.
        loop_->session.control.hold_release_um = 33.0;
        loop_->session.tracking.detector.max_eccentricity = 0.45;
        window_ = std::make_unique<MainWindow>(*loop_, nullptr);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    }
    void cleanup() { window_.reset(); }

    void docksExist() {
        QVERIFY(window_->findChild<QDockWidget*>("ControlDock"));
        QVERIFY(window_->findChild<QDockWidget*>("TrackingDock"));
    }

    void fieldMagnitudeReachesTheLoop() {
        auto* field = window_->controlPanel()->findChild<QDoubleSpinBox*>("fieldMagnitude");
        QVERIFY(field);
        QCOMPARE(field->value(), loop_->session.control.field_magnitude_mT);
        field->setValue(2.5);
        QCOMPARE(loop_->session.control.field_magnitude_mT, 2.5);
        QCOMPARE(loop_->session.control.hold_release_um, 33.0);
    }

    void modeFollowingAndPlannerReachTheLoop() {
        ControlPanel* panel = window_->controlPanel();
        auto* mode = panel->findChild<QComboBox*>("controlMode");
        auto* following = panel->findChild<QComboBox*>("pathFollowing");
        auto* end = panel->findChild<QComboBox*>("endOfPath");
        auto* planner = panel->findChild<QCheckBox*>("planner");
        auto* n = panel->findChild<QSpinBox*>("paperN");
        QVERIFY(mode && following && end && planner && n);
        mode->setCurrentIndex(mode->findData(static_cast<int>(control::ControllerMode::Paper)));
        QCOMPARE(loop_->session.control.mode, control::ControllerMode::Paper);
        QVERIFY(n->isEnabled());
        n->setValue(17);
        QCOMPARE(loop_->session.control.paper_window_n, 17);
        // The authors' own code is a mode of its own: its N is not Algorithm 1's.
        mode->setCurrentIndex(
            mode->findData(static_cast<int>(control::ControllerMode::PaperAsCoded)));
        QCOMPARE(loop_->session.control.mode, control::ControllerMode::PaperAsCoded);
        QVERIFY(!n->isEnabled());
        mode->setCurrentIndex(mode->findData(static_cast<int>(control::ControllerMode::Paper)));
        following->setCurrentIndex(
            following->findData(static_cast<int>(control::PathFollowing::NodeByNode)));
        QCOMPARE(loop_->session.control.path_following, control::PathFollowing::NodeByNode);
        end->setCurrentIndex(end->findData(static_cast<int>(control::EndOfPath::Stop)));
        QCOMPARE(loop_->session.control.end_of_path, control::EndOfPath::Stop);
        planner->setChecked(!loop_->session.control.planner_enabled);
        QCOMPARE(loop_->session.control.planner_enabled, planner->isChecked());
        auto* arrival = panel->findChild<QDoubleSpinBox*>("arrivalThreshold");
        arrival->setValue(6.5);
        QCOMPARE(loop_->session.control.arrival_threshold_um, 6.5);
    }

    void everyControlHasATooltip() {
        for (QWidget* panel : {static_cast<QWidget*>(window_->controlPanel()),
                               static_cast<QWidget*>(window_->trackingPanel())}) {
            for (auto* w : panel->findChildren<QWidget*>()) {
                if (w->objectName().isEmpty() || w->objectName().startsWith("qt_"))
                    continue;
                QVERIFY2(!w->toolTip().isEmpty(), qPrintable(w->objectName()));
            }
        }
    }

    void armAndDisarmButtons() {
        auto* arm = window_->controlPanel()->findChild<QPushButton*>("armButton");
        auto* disarm = window_->controlPanel()->findChild<QPushButton*>("disarmButton");
        QVERIFY(arm && disarm);
        // No robot, no target: refused, and the panel says what is missing.
        arm->click();
        QVERIFY(!loop_->armed);
        auto* readiness = window_->controlPanel()->findChild<QLabel*>("armReadiness");
        QVERIFY2(readiness->text().contains("no robot is selected"), qPrintable(readiness->text()));
        // A tracked robot and a goal: Arm goes to the loop.
        auto s = std::make_shared<pipeline::LoopSnapshot>(*loop_->snapshot);
        s->telemetry.track_state = RobotTrackState::Tracking;
        s->goal_um = LabVec_um{10.0, 10.0};
        loop_->snapshot = s;
        window_->refresh();
        arm->click();
        QVERIFY(loop_->armed);
        disarm->click();
        QVERIFY(!loop_->armed);
    }

    void trackingReachesTheLoop() {
        TrackingPanel* panel = window_->trackingPanel();
        auto* polarity = panel->findChild<QComboBox*>("polarity");
        auto* automatic = panel->findChild<QCheckBox*>("autoThreshold");
        auto* threshold = panel->findChild<QDoubleSpinBox*>("threshold");
        auto* min_d = panel->findChild<QDoubleSpinBox*>("minDiameter");
        auto* max_d = panel->findChild<QDoubleSpinBox*>("maxDiameter");
        QVERIFY(polarity && automatic && threshold && min_d && max_d);
        polarity->setCurrentIndex(polarity->findData(static_cast<int>(vision::Polarity::Bright)));
        QCOMPARE(loop_->session.tracking.detector.polarity, vision::Polarity::Bright);
        automatic->setChecked(false);
        QVERIFY(threshold->isEnabled());
        threshold->setValue(23.0);
        QCOMPARE(loop_->session.tracking.detector.threshold.value_or(-1.0), 23.0);
        automatic->setChecked(true);
        QVERIFY(!loop_->session.tracking.detector.threshold.has_value());
        min_d->setValue(2.0);
        max_d->setValue(8.0);
        QCOMPARE(loop_->session.tracking.detector.min_diameter_um.value_or(-1.0), 2.0);
        QCOMPARE(loop_->session.tracking.detector.max_diameter_um.value_or(-1.0), 8.0);
        QCOMPARE(loop_->session.tracking.detector.max_eccentricity, 0.45);
    }

    void searchRegionReachesTheLoopAndStaysUnsetAtItsDefault() {
        auto* region = window_->trackingPanel()->findChild<QDoubleSpinBox*>("searchRegion");
        QVERIFY(region);
        const double diameter_um = loop_->session.tracking.detector.diameter_um;
        // Shown at the loop's default (four diameters) while the setting is unset.
        QCOMPARE(region->value(), std::round(40.0 * diameter_um) / 10.0);
        auto* polarity = window_->trackingPanel()->findChild<QComboBox*>("polarity");
        polarity->setCurrentIndex(polarity->findData(static_cast<int>(vision::Polarity::Bright)));
        QVERIFY(!loop_->session.tracking.roi_size_um.has_value());  // untouched: still unset
        region->setValue(30.0);
        QCOMPARE(loop_->session.tracking.roi_size_um.value_or(-1.0), 30.0);
        // The range is what the settings accept: 2 to 40 diameters.
        region->setValue(1.0);
        QCOMPARE(region->value(), std::round(20.0 * diameter_um) / 10.0);
    }

    void aSnapshotIsSavedAtTheCameraResolution() {
        QTemporaryDir dir;
        const QString file = dir.filePath("snap.png");
        window_->refresh();
        QVERIFY(window_->saveSnapshotTo(file));
        const QImage saved(file);
        QVERIFY(!saved.isNull());
        QCOMPARE(saved.width(), loop_->snapshot->frame->image.cols);
        QCOMPARE(saved.height(), loop_->snapshot->frame->image.rows);
        // A folder that does not exist: no file, and the error strip names the path.
        const QString bad = dir.filePath("no/such/folder/snap.png");
        QVERIFY(!window_->saveSnapshotTo(bad));
        auto* banner = window_->findChild<QLabel*>("banner");
        QVERIFY(banner);
        QVERIFY2(banner->text().contains("no/such/folder"), qPrintable(banner->text()));
    }

    void setSettingsDoesNotEchoToTheLoop() {
        control::ControllerSettings s;
        s.field_magnitude_mT = 3.25;
        const double before = loop_->session.control.field_magnitude_mT;
        window_->controlPanel()->setSettings(s);
        QCOMPARE(loop_->session.control.field_magnitude_mT, before);
        QCOMPARE(window_->controlPanel()->settings().field_magnitude_mT, 3.25);
    }

    void exportThenImportRoundTrips() {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString file = dir.filePath("session.json");
        window_->controlPanel()->findChild<QDoubleSpinBox*>("fieldMagnitude")->setValue(2.75);
        QVERIFY(window_->exportSettingsTo(file));
        // Change it again, then import: the exported value must come back, live (no restart
        // since the devices are the same) and in the panel.
        window_->controlPanel()->findChild<QDoubleSpinBox*>("fieldMagnitude")->setValue(0.5);
        QCOMPARE(loop_->session.control.field_magnitude_mT, 0.5);
        QVERIFY(window_->importSettingsFrom(file));
        QCOMPARE(loop_->session.control.field_magnitude_mT, 2.75);
        QCOMPARE(loop_->session.control.hold_release_um, 33.0);
        QCOMPARE(window_->controlPanel()->settings().field_magnitude_mT, 2.75);
        QCOMPARE(loop_->restart_count, 0);
    }

    void importWithNewDevicesRestarts() {
        QTemporaryDir dir;
        const QString file = dir.filePath("session.json");
        QVERIFY(window_->exportSettingsTo(file));
        loop_->session.simulation.speed_um_s += 1.0;  // the running loop differs from the file
        QVERIFY(window_->importSettingsFrom(file));
        QCOMPARE(loop_->restart_count, 1);
    }

    void badFileShowsTheKey() {
        QTemporaryDir dir;
        const QString file = dir.filePath("bad.json");
        QFile f(file);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(R"({"control": {"no_such_knob": 1}})");
        f.close();
        const double before = loop_->session.control.field_magnitude_mT;
        QVERIFY(!window_->importSettingsFrom(file));
        QCOMPARE(loop_->session.control.field_magnitude_mT, before);
        auto* banner = window_->findChild<QLabel*>("banner");
        QVERIFY(banner);
        QVERIFY2(banner->text().contains("no_such_knob"), qPrintable(banner->text()));
        // It stays up across new frames until a session action succeeds.
        loop_->snapshot = makeSnapshot({{110.0, 120.0}});
        window_->refresh();
        QVERIFY(banner->isVisibleTo(window_.get()));
        QVERIFY(banner->text().contains("no_such_knob"));
    }

  private:
    std::unique_ptr<FakeLoop> loop_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(PanelsTest)
#include "PanelsTest.moc"
