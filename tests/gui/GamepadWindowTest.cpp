// The gamepad in the real window on a fake loop, with SDL's virtual joystick (no /dev/input
// needed): no pad is a status line and nothing else; a pad attached after start is picked up;
// in manual field mode the left stick points the manual field (the compass turns, the loop
// gets the direction through the compass's path), in other modes it does nothing; A arms (and
// is refused like the Arm action), B stops as Space does; unplugging it is a status line.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QStandardPaths>
#include <QtTest>

#include <cmath>
#include <numbers>

#include "CompassWidget.h"
#include "ControlPanel.h"
#include "FakeLoop.h"
#include "FieldModeBox.h"
#include "GamepadControl.h"
#include "MainWindow.h"
#include "ScreenshotPath.h"
#include "support/VirtualGamepad.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::test::VirtualGamepad;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

namespace {

// Generous: a loaded 2-core machine; the poll itself runs every 16 ms.
constexpr int kTimeout_ms = 10000;

void tilt(VirtualGamepad& pad, double deg) {
    const double a = deg * std::numbers::pi / 180.0;
    pad.setLeftStick(static_cast<int>(std::lround(32767.0 * std::cos(a))),
                     static_cast<int>(std::lround(-32767.0 * std::sin(a))));
}

}  // namespace

class GamepadWindowTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        const int present = microsteer::test::sdlJoysticksPresent();
        if (present != 0)
            QSKIP("SDL sees a joystick already: these tests count virtual pads");
    }

    void init() {
        loop_ = std::make_unique<FakeLoop>();
        loop_->snapshot = makeSnapshot({{100.0, 120.0}});
        window_ = std::make_unique<MainWindow>(*loop_, nullptr);
        window_->resize(1500, 1400);  // tall enough for the whole Control dock
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    }
    void cleanup() { window_.reset(); }

    QLabel* statusLine() { return window_->controlPanel()->findChild<QLabel*>("gamepadStatus"); }
    QLabel* banner() { return window_->findChild<QLabel*>("banner"); }

    void chooseMode(pipeline::FieldMode mode) {
        auto* box = window_->controlPanel()->findChild<QComboBox*>("fieldMode");
        QVERIFY(box);
        box->setCurrentIndex(box->findData(static_cast<int>(mode)));
    }

    // The Control panel from the field mode down to the gamepad's line, for the user guide.
    void saveFieldPart(const QString& name) {
        ControlPanel* panel = window_->controlPanel();
        QCoreApplication::processEvents();
        const int top = panel->fieldModes().geometry().top();
        const int bottom = statusLine()->geometry().bottom() + 8;
        panel->grab(QRect(0, top, panel->width(), bottom - top))
            .save(ui::test::screenshotPath(name));
    }

    void withoutAPadTheLineSaysSoAndNothingElseHappens() {
        QVERIFY(!statusLine()->isVisible());  // no gamepad started: no line
        QVERIFY(window_->findChild<QLabel*>("gamepadLabel") == nullptr);
        window_->startGamepad();
        QVERIFY(statusLine()->isVisible());
        QCOMPARE(statusLine()->text(), QString("Gamepad: none"));
        QVERIFY(statusLine()->toolTip().contains("B (east) = STOP"));
        auto* bar_line = window_->findChild<QLabel*>("gamepadLabel");
        QVERIFY(bar_line && bar_line->isVisible());
        QCOMPARE(bar_line->text(), QString("Gamepad: none"));
        window_->gamepad()->poll();
        window_->refresh();
        QVERIFY(!banner()->isVisible());
        QCOMPARE(loop_->field_mode_count, 0);
        QCOMPARE(loop_->emergency_stop_count, 0);
        QVERIFY(!loop_->armed);
    }

    void theStickPointsTheManualFieldAndTheButtonsArmAndStop() {
        window_->startGamepad();
        QCOMPARE(statusLine()->text(), QString("Gamepad: none"));
        // Plugged in after start.
        VirtualGamepad pad("Virtual test pad");
        QVERIFY2(pad.attached(), pad.error().c_str());
        QTRY_VERIFY_WITH_TIMEOUT(statusLine()->text().startsWith("Gamepad: Virtual test pad"),
                                 kTimeout_ms);

        // Closed-loop mode: the stick is not the field.
        tilt(pad, 90.0);
        window_->gamepad()->poll();
        window_->gamepad()->poll();
        QCOMPARE(loop_->field_mode_count, 0);
        QVERIFY(statusLine()->text().contains("manual field mode only"));

        chooseMode(pipeline::FieldMode::Manual);
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::Manual);
        auto* magnitude = window_->controlPanel()->findChild<QDoubleSpinBox*>("manualField");
        magnitude->setValue(1.5);
        auto* compass = window_->controlPanel()->findChild<CompassWidget*>("fieldCompass");
        QVERIFY(compass);
        // Up on the stick: +90° in the lab frame (the controller's y axis points down).
        QTRY_COMPARE_WITH_TIMEOUT(loop_->session.field.manual_direction_deg, 90.0, kTimeout_ms);
        QCOMPARE(compass->direction_deg(), 90.0);
        QCOMPARE(loop_->session.field.mode, pipeline::FieldMode::Manual);
        QCOMPARE(loop_->session.field.manual_magnitude_mT, 1.5);  // the box's, not the stick's
        QTRY_VERIFY_WITH_TIMEOUT(statusLine()->text().contains("stick → 90°"), kTimeout_ms);
        QCOMPARE(window_->findChild<QLabel*>("gamepadLabel")->text(),
                 QString("Gamepad: Virtual test pad"));
        saveFieldPart("control-gamepad.png");

        tilt(pad, -135.0);
        QTRY_COMPARE_WITH_TIMEOUT(loop_->session.field.manual_direction_deg, -135.0, kTimeout_ms);
        QCOMPARE(compass->direction_deg(), -135.0);
        // Let go: the direction stays, as the compass's does, and nothing more is sent.
        pad.setLeftStick(0, 0);
        window_->gamepad()->poll();
        const int sent = loop_->field_mode_count;
        window_->gamepad()->poll();
        QCOMPARE(loop_->field_mode_count, sent);
        QCOMPARE(loop_->session.field.manual_direction_deg, -135.0);
        QVERIFY(statusLine()->text().contains("stick sets the field direction"));

        // A: Arm (manual mode needs no robot).
        pad.setButton(SDL_CONTROLLER_BUTTON_A, true);
        QTRY_VERIFY_WITH_TIMEOUT(loop_->armed, kTimeout_ms);
        pad.setButton(SDL_CONTROLLER_BUTTON_A, false);
        // B: STOP, as Space: coils to zero at once, disarmed, the STOP strip.
        pad.setButton(SDL_CONTROLLER_BUTTON_B, true);
        QTRY_COMPARE_WITH_TIMEOUT(loop_->emergency_stop_count, 1, kTimeout_ms);
        QVERIFY(!loop_->armed);
        QVERIFY(banner()->isVisible());
        QVERIFY(banner()->text().startsWith("EMERGENCY STOP"));
        // Held down: one stop, not one per poll.
        window_->gamepad()->poll();
        window_->gamepad()->poll();
        QCOMPARE(loop_->emergency_stop_count, 1);
        pad.setButton(SDL_CONTROLLER_BUTTON_B, false);

        // Unplugged: a status line, nothing else.
        pad.detach();
        QTRY_COMPARE_WITH_TIMEOUT(statusLine()->text(), QString("Gamepad: none"), kTimeout_ms);
        QCOMPARE(window_->findChild<QLabel*>("gamepadLabel")->text(), QString("Gamepad: none"));
        QVERIFY(banner()->text().startsWith("EMERGENCY STOP"));  // still the STOP, no error
        QCOMPARE(loop_->emergency_stop_count, 1);
        QCOMPARE(loop_->session.field.manual_direction_deg, -135.0);
    }

    void stopWorksInEveryModeAndArmIsRefusedLikeTheArmAction() {
        window_->startGamepad();
        VirtualGamepad pad;
        QVERIFY2(pad.attached(), pad.error().c_str());
        QTRY_VERIFY_WITH_TIMEOUT(window_->gamepad()->reading().connected, kTimeout_ms);
        window_->refresh();
        // Closed loop without a selected robot: Arm is refused, and says why.
        pad.setButton(SDL_CONTROLLER_BUTTON_A, true);
        auto* readiness = window_->controlPanel()->findChild<QLabel*>("armReadiness");
        QTRY_VERIFY_WITH_TIMEOUT(readiness->text().startsWith("Cannot arm: no robot"), kTimeout_ms);
        QVERIFY(!loop_->armed);
        pad.setButton(SDL_CONTROLLER_BUTTON_A, false);
        for (pipeline::FieldMode mode :
             {pipeline::FieldMode::ClosedLoop, pipeline::FieldMode::Rolling,
              pipeline::FieldMode::ClosedLoopRolling}) {
            chooseMode(mode);
            const int before = loop_->emergency_stop_count;
            pad.setButton(SDL_CONTROLLER_BUTTON_B, true);
            QTRY_COMPARE_WITH_TIMEOUT(loop_->emergency_stop_count, before + 1, kTimeout_ms);
            pad.setButton(SDL_CONTROLLER_BUTTON_B, false);
            window_->gamepad()->poll();
        }
        // STOP and Arm in the same poll: STOP wins.
        chooseMode(pipeline::FieldMode::Rolling);
        pad.setButton(SDL_CONTROLLER_BUTTON_A, true);
        pad.setButton(SDL_CONTROLLER_BUTTON_B, true);
        window_->gamepad()->poll();
        QVERIFY(!loop_->armed);
    }

  private:
    std::unique_ptr<FakeLoop> loop_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(GamepadWindowTest)
#include "GamepadWindowTest.moc"
