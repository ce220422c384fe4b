// The Source and Coils docks on a fake loop: Start and Connect restart the loop with the spec,
// world, camera requests and limits the widgets show (keeping everything else), Stop stops it,
// a failing restart lands in the error strip (no dialog) and the window stays usable, and the
// spec strings round-trip through the choice values.
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "CoilBackendChoice.h"
#include "CoilsPanel.h"
#include "FakeLoop.h"
#include "MainWindow.h"
#include "SourceChoice.h"
#include "SourcePanel.h"
#include "microsteer/camera/VideoDeviceInfo.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

class DevicePanelsTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY(settings_dir_.isValid());
        // Remembered paths and layouts from other runs must not leak into these tests.
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir_.path());
    }

    void init() {
        QSettings().clear();
        loop_ = std::make_unique<FakeLoop>();
        loop_->snapshot = makeSnapshot({{100.0, 120.0}});
        // Values no device panel shows: a restart must carry them through.
        loop_->session.control.hold_release_um = 33.0;
        loop_->session.tracking.detector.max_eccentricity = 0.45;
        window_ = std::make_unique<MainWindow>(*loop_, nullptr);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        window_->refresh();
    }
    void cleanup() { window_.reset(); }

    void specsRoundTripThroughTheChoices() {
        for (const char* spec :
             {"sim", "opencv:2", "genicam:fake", "genicam:", "file:/a b/run.avi",
              "images:frames/img_%04d.png", "replay:run1", "opencv:v4l2src ! appsink"}) {
            QCOMPARE(SourceChoice::fromSpec(spec).toSpec(), std::string(spec));
        }
        QCOMPARE(SourceChoice::fromSpec("opencv:2").kind, SourceKind::Camera);
        QCOMPARE(SourceChoice::fromSpec("opencv:v4l2src ! appsink").kind, SourceKind::Other);
        QCOMPARE(SourceChoice::fromSpec("").kind, SourceKind::Simulated);
        for (const char* spec : {"sim", "tty:/dev/ttyUSB0", "usb:2341:0043", "usb:2341:0043:A1"}) {
            QCOMPARE(CoilBackendChoice::fromSpec(spec).toSpec(), std::string(spec));
        }
        QCOMPARE(CoilBackendChoice::fromSpec("usb:2341:0043").backend, CoilBackend::Usb);
    }

    void startOnAVideoFileRestartsWithItsSpec() {
        SourcePanel* panel = window_->sourcePanel();
        QVERIFY(panel);
        kind()->setCurrentIndex(static_cast<int>(SourceKind::VideoFile));
        panel->findChild<QLineEdit*>("videoPath")->setText("/data/run 1.avi");
        panel->findChild<QDoubleSpinBox*>("umPerPx")->setValue(0.5);
        QCOMPARE(loop_->restart_count, 0);  // nothing happens before Start
        click("sourceStart");
        QCOMPARE(loop_->restart_count, 1);
        const pipeline::PipelineSettings& s = loop_->restarts.back();
        QCOMPARE(s.source.spec, std::string("file:/data/run 1.avi"));
        QCOMPARE(s.source.um_per_px, 0.5);
        QCOMPARE(s.control.hold_release_um, 33.0);
        QCOMPARE(s.tracking.detector.max_eccentricity, 0.45);
        QCOMPARE(s.coils.spec, std::string("sim"));
    }

    void genicamRequestsReachTheSettings() {
        SourcePanel* panel = window_->sourcePanel();
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Genicam));
        panel->findChild<QComboBox*>("genicamDevice")->setEditText("fake");
        panel->findChild<QDoubleSpinBox*>("sourceFps")->setValue(25.0);
        panel->findChild<QCheckBox*>("genicamSetExposure")->setChecked(true);
        panel->findChild<QDoubleSpinBox*>("genicamExposure")->setValue(4000.0);
        panel->findChild<QCheckBox*>("genicamSetRoi")->setChecked(true);
        panel->findChild<QSpinBox*>("genicamRoiX")->setValue(32);
        panel->findChild<QSpinBox*>("genicamRoiY")->setValue(16);
        panel->findChild<QSpinBox*>("genicamRoiWidth")->setValue(320);
        panel->findChild<QSpinBox*>("genicamRoiHeight")->setValue(240);
        click("sourceStart");
        QCOMPARE(loop_->restart_count, 1);
        const pipeline::SourceSettings& s = loop_->restarts.back().source;
        QCOMPARE(s.spec, std::string("genicam:fake"));
        QVERIFY(s.genicam.frame_rate_fps && *s.genicam.frame_rate_fps == 25.0);
        QVERIFY(s.genicam.exposure_us && *s.genicam.exposure_us == 4000.0);
        // Gain left unchecked: the camera keeps its own, it is not set to 0 dB.
        QVERIFY(!s.genicam.gain_dB);
        QVERIFY(s.genicam.roi);
        QCOMPARE(*s.genicam.roi, (camera::GenicamRoi{32, 16, 320, 240}));
    }

    void simulatedWorldParametersReachTheSettings() {
        SourcePanel* panel = window_->sourcePanel();
        QCOMPARE(kind()->currentIndex(), static_cast<int>(SourceKind::Simulated));
        panel->findChild<QSpinBox*>("simBeads")->setValue(12);
        panel->findChild<QDoubleSpinBox*>("simSpeed")->setValue(5.5);
        panel->findChild<QCheckBox*>("simRandomOffset")->setChecked(false);
        panel->findChild<QDoubleSpinBox*>("simOffset")->setValue(-40.0);
        panel->findChild<QDoubleSpinBox*>("simNoise")->setValue(2.0);
        panel->findChild<QSpinBox*>("simSeed")->setValue(7);
        panel->findChild<QDoubleSpinBox*>("sourceFps")->setValue(50.0);
        click("sourceStart");
        const pipeline::PipelineSettings& s = loop_->restarts.back();
        QCOMPARE(s.source.spec, std::string("sim"));
        QCOMPARE(s.simulation.distractor_count, 12);
        QCOMPARE(s.simulation.speed_um_s, 5.5);
        QVERIFY(s.simulation.offset_deg && *s.simulation.offset_deg == -40.0);
        QCOMPARE(s.simulation.noise_scale, 2.0);
        QCOMPARE(s.simulation.seed, std::uint64_t{7});
        QCOMPARE(s.simulation.fps, 50.0);

        // Random offset: unset, so the world draws it from the seed.
        panel->findChild<QCheckBox*>("simRandomOffset")->setChecked(true);
        click("sourceStart");
        QVERIFY(!loop_->restarts.back().simulation.offset_deg);
    }

    void eachKindKeepsItsOwnScale() {
        auto* scale = window_->sourcePanel()->findChild<QDoubleSpinBox*>("umPerPx");
        const double sim_scale = scale->value();
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Camera));
        scale->setValue(1.25);
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Simulated));
        QCOMPARE(scale->value(), sim_scale);
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Camera));
        QCOMPARE(scale->value(), 1.25);
        window_->sourcePanel()->findChild<QSpinBox*>("cameraIndex")->setValue(3);
        click("sourceStart");
        QCOMPARE(loop_->restarts.back().source.spec, std::string("opencv:3"));
        QCOMPARE(loop_->restarts.back().source.um_per_px, 1.25);
        QCOMPARE(loop_->restarts.back().simulation.um_per_px, sim_scale);
    }

    void theCameraPageListsTheVideoDevicesTheKernelHas() {
        auto* list = window_->sourcePanel()->findChild<QComboBox*>("cameraDevices");
        QVERIFY(list);
        const std::vector<camera::VideoDeviceInfo> devices = camera::listVideoDevices();
        if (devices.empty()) {
            // One line saying so, which sets nothing.
            QCOMPARE(list->count(), 1);
            QVERIFY(!list->itemData(0).isValid());
            return;
        }
        QCOMPARE(list->count(), static_cast<int>(devices.size()));
        const int last = list->count() - 1;
        list->setCurrentIndex(last);
        emit list->activated(last);
        QCOMPARE(window_->sourcePanel()->findChild<QSpinBox*>("cameraIndex")->value(),
                 devices.back().index);
    }

    void stopStopsTheLoop() {
        const int before = loop_->stop_count;
        click("sourceStop");
        QCOMPARE(loop_->stop_count, before + 1);
        QCOMPARE(loop_->restart_count, 0);
    }

    void aFailingStartShowsTheErrorAndTheWindowStaysUsable() {
        loop_->restart_error =
            Error{ErrorCategory::Disconnected, "GenICam camera 'nope' not found"};
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Genicam));
        window_->sourcePanel()->findChild<QComboBox*>("genicamDevice")->setEditText("nope");
        click("sourceStart");
        QCOMPARE(loop_->restart_count, 1);
        QVERIFY(!QApplication::activeModalWidget());
        QLabel* banner = window_->findChild<QLabel*>("banner");
        QVERIFY(banner->isVisible());
        QVERIFY2(banner->text().contains("genicam:nope") &&
                     banner->text().contains("'nope' not found") &&
                     banner->text().contains("Refresh"),
                 qPrintable(banner->text()));
        // A snapshot arriving meanwhile (the last frame) keeps the error up.
        loop_->snapshot = makeSnapshot({{200.0, 100.0}});
        window_->refresh();
        QVERIFY(banner->isVisible());

        // Pick something that works: the strip clears and the loop runs on it.
        loop_->restart_error.reset();
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Simulated));
        click("sourceStart");
        QCOMPARE(loop_->restart_count, 2);
        QCOMPARE(loop_->restarts.back().source.spec, std::string("sim"));
        QVERIFY(!banner->isVisible());
        // Still steerable after all that.
        window_->emergencyStopAction()->trigger();
        QCOMPARE(loop_->emergency_stop_count, 1);
    }

    void coilsConnectBuildsTheSpecAndLimits() {
        CoilsPanel* panel = window_->coilsPanel();
        QVERIFY(panel);
        auto* backend = panel->findChild<QComboBox*>("coilBackend");
        auto* device = panel->findChild<QComboBox*>("coilDevice");
        QVERIFY(!device->isEnabled());  // the simulated coils need no device
        backend->setCurrentIndex(static_cast<int>(CoilBackend::SerialPort));
        QVERIFY(device->isEnabled());
        device->setEditText("/dev/ttyUSB0");
        panel->findChild<QDoubleSpinBox*>("coilLimit2")->setValue(1.5);
        panel->findChild<QDoubleSpinBox*>("coilSlew")->setValue(7.0);
        auto* protocol = panel->findChild<QComboBox*>("coilProtocol");
        protocol->setCurrentIndex(protocol->findData(QStringLiteral("serialtransfer")));
        click("coilConnect");
        QCOMPARE(loop_->restart_count, 1);
        const pipeline::PipelineSettings& s = loop_->restarts.back();
        QCOMPARE(s.coils.spec, std::string("tty:/dev/ttyUSB0"));
        QCOMPARE(s.coils.protocol, std::string("serialtransfer"));
        QCOMPARE(s.coils.limits.max_abs_A[2], 1.5);
        QCOMPARE(s.coils.limits.max_abs_A[0], coils::CurrentLimits::kDefaultMaxAbs_A);
        QCOMPARE(s.coils.limits.max_slew_A_per_s, 7.0);
        QCOMPARE(s.source.spec, std::string("sim"));  // the source is left alone
        QCOMPARE(s.control.hold_release_um, 33.0);

        // The older lab firmware (main2) is a protocol of its own.
        protocol->setCurrentIndex(protocol->findData(QStringLiteral("serialtransfer-main2")));
        click("coilConnect");
        QCOMPARE(loop_->restarts.back().coils.protocol, std::string("serialtransfer-main2"));
        protocol->setCurrentIndex(protocol->findData(QStringLiteral("serialtransfer")));
        // USB, then back to the serial port: each backend keeps what was typed for it.
        backend->setCurrentIndex(static_cast<int>(CoilBackend::Usb));
        device->setEditText("2341:0043");
        click("coilConnect");
        QCOMPARE(loop_->restarts.back().coils.spec, std::string("usb:2341:0043"));
        backend->setCurrentIndex(static_cast<int>(CoilBackend::SerialPort));
        QCOMPARE(device->currentText(), QStringLiteral("/dev/ttyUSB0"));
        backend->setCurrentIndex(static_cast<int>(CoilBackend::Simulated));
        click("coilConnect");
        QCOMPARE(loop_->restarts.back().coils.spec, std::string("sim"));
    }

    void coilsRefreshListsWhatIsPluggedInAndKeepsTheTypedPort() {
        CoilsPanel* panel = window_->coilsPanel();
        auto* backend = panel->findChild<QComboBox*>("coilBackend");
        auto* device = panel->findChild<QComboBox*>("coilDevice");
        backend->setCurrentIndex(static_cast<int>(CoilBackend::SerialPort));
        device->setEditText("/dev/ttyTYPED");
        panel->refreshDevices();
        QCOMPARE(device->currentText(), QStringLiteral("/dev/ttyTYPED"));
        // Says what it found, even when it is nothing (containers have no ports).
        QVERIFY(panel->findChild<QLabel*>("coilScanStatus")->text().contains("serial port"));
    }

    void aLargeSeedFromAConfigSurvivesAStart() {
        loop_->session.simulation.seed = 1ull << 40;
        window_->sourcePanel()->setSettings(loop_->session);
        click("sourceStart");
        QCOMPARE(loop_->restarts.back().simulation.seed, std::uint64_t{1} << 40);
    }

    void aFailingConnectShowsTheError() {
        loop_->restart_error = Error{ErrorCategory::Disconnected, "tty:/dev/ttyNONE: no such port"};
        loop_->restart_failing_device = pipeline::DeviceRole::Coils;
        auto* backend = window_->coilsPanel()->findChild<QComboBox*>("coilBackend");
        backend->setCurrentIndex(static_cast<int>(CoilBackend::SerialPort));
        window_->coilsPanel()->findChild<QComboBox*>("coilDevice")->setEditText("/dev/ttyNONE");
        click("coilConnect");
        QVERIFY(!QApplication::activeModalWidget());
        QLabel* banner = window_->findChild<QLabel*>("banner");
        QVERIFY(banner->isVisible());
        QVERIFY2(banner->text().contains("no such port") && banner->text().contains("Connect"),
                 qPrintable(banner->text()));

        // Now the source fails with those coils still chosen: the strip points at both panels.
        window_->sourcePanel()
            ->findChild<QComboBox*>("sourceKind")
            ->setCurrentIndex(static_cast<int>(SourceKind::Simulated));
        click("sourceStart");
        QCOMPARE(loop_->restarts.back().coils.spec, std::string("tty:/dev/ttyNONE"));
        QVERIFY2(
            banner->text().contains("Coils panel") && banner->text().contains("tty:/dev/ttyNONE"),
            qPrintable(banner->text()));
    }

    void importShowsTheDeviceSettingsInThePanels() {
        QTemporaryDir dir;
        const QString path = dir.filePath("s.json");
        QFile file(path);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write(R"({"source": {"spec": "file:/x/y.avi"}, "coils": {"max_slew_A_per_s": 3.5}})");
        file.close();
        QVERIFY(window_->importSettingsFrom(path));
        QCOMPARE(kind()->currentIndex(), static_cast<int>(SourceKind::VideoFile));
        QCOMPARE(window_->sourcePanel()->findChild<QLineEdit*>("videoPath")->text(),
                 QStringLiteral("/x/y.avi"));
        QCOMPARE(window_->coilsPanel()->findChild<QDoubleSpinBox*>("coilSlew")->value(), 3.5);
    }

    void genicamRefreshKeepsWhatWasTyped() {
        SourcePanel* panel = window_->sourcePanel();
        auto* device = panel->findChild<QComboBox*>("genicamDevice");
        auto* refresh = panel->findChild<QPushButton*>("sourceRefresh");
        kind()->setCurrentIndex(static_cast<int>(SourceKind::Genicam));
        device->setEditText("Basler-acA1300-1234");
        QSignalSpy done(panel, &SourcePanel::devicesRefreshed);
        refresh->click();
        QVERIFY(!refresh->isEnabled());  // the scan runs in the background
        // GigE discovery takes about a second; allow for a loaded machine.
        QVERIFY(done.wait(15000));
        QVERIFY(refresh->isEnabled());
        QCOMPARE(device->itemText(0), QStringLiteral("fake"));
        QCOMPARE(device->currentText(), QStringLiteral("Basler-acA1300-1234"));
        // The screenshot of the GenICam page for the user guide / a look.
        panel->grab().save(QStringLiteral(MICROSTEER_BINARY_DIR "/source_genicam.png"));
    }

  private:
    QComboBox* kind() const { return window_->sourcePanel()->findChild<QComboBox*>("sourceKind"); }
    void click(const char* name) {
        auto* button = window_->findChild<QPushButton*>(name);
        QVERIFY2(button, name);
        button->click();
        window_->refresh();  // what the window says about the port's new state
    }

    QTemporaryDir settings_dir_;
    std::unique_ptr<FakeLoop> loop_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(DevicePanelsTest)
#include "DevicePanelsTest.moc"
