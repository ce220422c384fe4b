// The Control dock's field modes on a fake loop: the mode reaches the loop, the compass sets
// the manual direction with the mouse and turns it with the arrow keys, rolling parameters
// reach the loop (alpha left to the controller in closed-loop rolling), and a script is read
// before it is sent (a bad one is refused with its line). Saves a picture of each page.
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <fstream>

#include "CompassWidget.h"
#include "ControlPanel.h"
#include "FakeLoop.h"
#include "FieldModeBox.h"
#include "MainWindow.h"
#include "ScreenshotPath.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

class FieldModePanelTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void init() {
        loop_ = std::make_unique<FakeLoop>();
        loop_->snapshot = makeSnapshot({{100.0, 120.0}});
        window_ = std::make_unique<MainWindow>(*loop_, nullptr);
        window_->resize(1500, 1400);  // tall enough for the whole Control dock
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    }
    void cleanup() { window_.reset(); }

    void chooseMode(pipeline::FieldMode mode) {
        auto* box = window_->controlPanel()->findChild<QComboBox*>("fieldMode");
        QVERIFY(box);
        box->setCurrentIndex(box->findData(static_cast<int>(mode)));
    }

    // The field-mode part of the Control dock as the user sees it, for the user guide.
    void savePanel(const QString& name) {
        FieldModeBox& box = window_->controlPanel()->fieldModes();
        QCoreApplication::processEvents();
        box.grab().save(test::screenshotPath(name));
    }

    void theModeReachesTheLoop() {
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::ClosedLoop);
        chooseMode(pipeline::FieldMode::Rolling);
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::Rolling);
        QVERIFY(loop_->field_script == nullptr);
    }

    void theCompassSetsAndTurnsTheManualDirection() {
        chooseMode(pipeline::FieldMode::Manual);
        auto* compass = window_->controlPanel()->findChild<CompassWidget*>("fieldCompass");
        QVERIFY(compass);
        QVERIFY(compass->isVisible());
        // Up and to the right of the centre: 45 degrees in the lab frame (y up).
        const QPoint centre = compass->rect().center();
        QTest::mouseClick(compass, Qt::LeftButton, {}, centre + QPoint(30, -30));
        QVERIFY(std::abs(loop_->session.field.manual_direction_deg - 45.0) < 3.0);
        const double before = loop_->session.field.manual_direction_deg;
        QTest::keyClick(compass, Qt::Key_Left);
        QCOMPARE(loop_->session.field.manual_direction_deg, before + 5.0);
        QTest::keyClick(compass, Qt::Key_Right, Qt::ShiftModifier);
        QCOMPARE(loop_->session.field.manual_direction_deg, before + 4.0);
        auto* magnitude = window_->controlPanel()->findChild<QDoubleSpinBox*>("manualField");
        magnitude->setValue(1.5);
        QCOMPARE(loop_->session.field.manual_magnitude_mT, 1.5);
        savePanel("control-manual-field.png");
    }

    void rollingParametersReachTheLoop() {
        chooseMode(pipeline::FieldMode::Rolling);
        auto* frequency = window_->controlPanel()->findChild<QDoubleSpinBox*>("rollingFrequency");
        auto* alpha = window_->controlPanel()->findChild<QDoubleSpinBox*>("rollingAlpha");
        QVERIFY(frequency && alpha);
        frequency->setValue(1.2);
        alpha->setValue(30.0);
        QCOMPARE(loop_->session.field.rolling_frequency_Hz, 1.2);
        QCOMPARE(loop_->session.field.rolling_alpha_deg, 30.0);
        QVERIFY(alpha->isEnabled());
        savePanel("control-rolling.png");
        chooseMode(pipeline::FieldMode::ClosedLoopRolling);
        QVERIFY(!alpha->isEnabled());  // the controller chooses alpha
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::ClosedLoopRolling);
    }

    void aScriptIsReadBeforeItIsSentAndABadOneIsRefused() {
        QTemporaryDir dir;
        const std::string good = (dir.path() + "/steps.csv").toStdString();
        std::ofstream(good) << "0,uniform,1,0,0\n2,rolling,2,1.5,90\n5,end\n";
        const std::string bad = (dir.path() + "/bad.csv").toStdString();
        std::ofstream(bad) << "0,uniform,1,0,0\n1,spin\n2,end\n";
        FieldModeBox& box = window_->controlPanel()->fieldModes();
        auto* status = window_->controlPanel()->findChild<QLabel*>("scriptStatus");
        QVERIFY(!box.loadScript(QString::fromStdString(bad)));
        QVERIFY(status->text().contains("line 2: unknown action 'spin'"));
        QVERIFY(loop_->field_script == nullptr);
        QVERIFY(box.loadScript(QString::fromStdString(good)));
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::Scripted);
        QVERIFY(loop_->field_script != nullptr);
        QCOMPARE(loop_->field_script->actions.size(), std::size_t{3});
        QVERIFY(status->text().contains("3 actions, 5.0 s"));
        savePanel("control-scripted.png");
    }

    void openLoopModesArmWithoutARobotButAScriptIsNeeded() {
        auto* arm = window_->controlPanel()->findChild<QPushButton*>("armButton");
        QVERIFY(arm);
        chooseMode(pipeline::FieldMode::Scripted);
        arm->click();
        QVERIFY(!loop_->armed);
        auto* readiness = window_->controlPanel()->findChild<QLabel*>("armReadiness");
        QVERIFY2(readiness->text().contains("no script"), qPrintable(readiness->text()));
        chooseMode(pipeline::FieldMode::Manual);
        arm->click();
        QVERIFY(loop_->armed);  // no robot selected, no goal: manual needs neither
        // Space is STOP in every mode, even while the compass has the keyboard.
        auto* compass = window_->controlPanel()->findChild<CompassWidget*>("fieldCompass");
        compass->setFocus();
        QTest::keyClick(compass, Qt::Key_Space);
        QCOMPARE(loop_->emergency_stop_count, 1);
        QVERIFY(!loop_->armed);
    }

  private:
    std::unique_ptr<FakeLoop> loop_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(FieldModePanelTest)
#include "FieldModePanelTest.moc"
