// Loop > Calibrate camera-to-coil frame on the real closed loop with a simulated microscope
// whose camera is mirrored and turned by 70 deg: the action runs calibrate-frame with the
// clicked robot, the result dialog shows the frame found, and Apply puts it into the session's
// settings; steering then reaches a target. The screenshot is the user guide's.
#include <QAction>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest>

#include <cmath>
#include <memory>

#include "ClosedLoopPort.h"
#include "FrameCalibrationControl.h"
#include "MainWindow.h"
#include "ScreenshotPath.h"
#include "SnapshotScene.h"
#include "Theme.h"
#include "VideoView.h"
#include "microsteer/core/Angles.h"

using namespace microsteer;
using namespace microsteer::ui;

namespace {

pipeline::PipelineSettings mountedWorld() {
    pipeline::PipelineSettings s;
    s.simulation.seed = 9;
    s.simulation.offset_deg = 0.0;  // so the frame's rotation is the camera's own
    s.simulation.camera_rotation_deg = 70.0;
    s.simulation.camera_mirror = true;
    s.simulation.realtime = false;  // as fast as the CPU allows
    return s;
}

}  // namespace

class FrameCalibrationWindowTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        applyInstrumentTheme(*qApp);
        QSettings().clear();
    }

    void calibratesAppliesAndThenSteers() {
        auto devices = pipeline::openDevices(mountedWorld());
        QVERIFY2(devices.ok(), devices.ok() ? "" : devices.error().message.c_str());
        auto port = ClosedLoopPort::start(std::move(devices.value()), mountedWorld());
        MainWindow window(*port, buildSnapshotScene);
        window.resize(1300, 900);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        VideoView* view = window.videoView();
        QTRY_VERIFY_WITH_TIMEOUT(view->snapshot() && !view->snapshot()->particles.empty(), 10000);
        view->fitToWindow();

        // Without a robot the action only says what to do.
        window.frameCalibration()->action()->trigger();
        QVERIFY(!window.frameCalibration()->resultDialog());

        selectTheRobot(window);
        window.frameCalibration()->action()->trigger();
        QTRY_VERIFY_WITH_TIMEOUT(window.frameCalibration()->resultDialog() != nullptr, 120000);
        QMessageBox* box = window.frameCalibration()->resultDialog();
        QVERIFY(box->text().contains("mirrored"));
        QVERIFY(!box->text().contains("not mirrored"));
        const auto& status = port->latestSnapshot()->frame_calibration;
        QVERIFY(status && status->fit);
        const double rotation = status->fit->frame.rotation_deg();
        QVERIFY2(std::abs(radToDeg(wrapAngle_rad(degToRad(rotation - 70.0)))) < 5.0,
                 qPrintable(QString::number(rotation)));
        QTest::qWait(200);
        window.refresh();
        saveScreenshot(window, *box);

        auto* apply = box->findChild<QPushButton*>("applyFrame");
        QVERIFY(apply && apply->isEnabled());
        apply->click();
        QVERIFY(port->settings().coils.camera_mirror);
        QCOMPARE(port->settings().coils.camera_rotation_deg, rotation);

        // Steering now works in this world: 30 um to the robot's right (image axes).
        const LabVec_um target = view->snapshot()->telemetry.robot_um + LabVec_um{30.0, 0.0};
        port->setTarget(target);
        port->arm();
        QTRY_VERIFY_WITH_TIMEOUT(
            view->snapshot()->telemetry.track_state == RobotTrackState::Tracking &&
                (view->snapshot()->telemetry.robot_um - target).norm() < 5.0,
            60000);
        QVERIFY(!view->snapshot()->fault);
    }

  private:
    // The window with the result dialog over it, as a user sees them.
    void saveScreenshot(MainWindow& window, QMessageBox& box) {
        QImage picture = window.grab().toImage();
        const QImage dialog = box.grab().toImage();
        QPainter painter(&picture);
        const QPoint at((picture.width() - dialog.width()) / 2,
                        (picture.height() - dialog.height()) / 2);
        painter.drawImage(at, dialog);
        painter.end();
        QVERIFY(picture.save(test::screenshotPath("calibrate-frame.png")));
    }

    void selectTheRobot(MainWindow& window) {
        VideoView* view = window.videoView();
        for (int attempt = 0; attempt < 5; ++attempt) {
            window.refresh();
            const pipeline::LoopSnapshot& s = *view->snapshot();
            const ParticleTruth& robot = s.frame->ground_truth->particles.at(0);
            const QPointF at =
                view->transform().toWidget(s.image_to_lab.toPixels(robot.position_um));
            QTest::mouseClick(view, Qt::LeftButton, {}, at.toPoint());
            QTest::qWait(200);
            window.refresh();
            if (view->snapshot()->telemetry.track_state == RobotTrackState::Tracking)
                return;
        }
        QFAIL("the robot could not be selected by clicking it");
    }
};

QTEST_MAIN(FrameCalibrationWindowTest)
#include "FrameCalibrationWindowTest.moc"
