// The session's settings outlive the window: closing remembers them, the next start recalls
// them; a damaged entry is reported and ignored, never a reason not to start. QSettings points
// at a temporary folder, so the test never touches the user's config.
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include "FakeLoop.h"
#include "LastSession.h"
#include "MainWindow.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

class LastSessionTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        QStandardPaths::setTestModeEnabled(true);
        QVERIFY(settings_dir_.isValid());
        QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings_dir_.path());
    }
    void init() { QSettings().clear(); }

    void nothingRememberedGivesNothing() {
        const RecalledSession r = recallSession();
        QVERIFY(!r.settings.has_value());
        QVERIFY(r.problem.empty());
    }

    void closingTheWindowRemembersTheSession() {
        FakeLoop loop;
        loop.snapshot = makeSnapshot({{100.0, 120.0}});
        loop.session.control.field_magnitude_mT = 2.25;
        loop.session.tracking.roi_size_um = 30.0;
        loop.session.source.spec = "file:/data/run7.avi";
        {
            MainWindow window(loop, nullptr);
            window.show();
            QVERIFY(QTest::qWaitForWindowExposed(&window));
            window.close();
        }
        const RecalledSession r = recallSession();
        QVERIFY2(r.settings.has_value(), r.problem.c_str());
        QCOMPARE(r.settings->control.field_magnitude_mT, 2.25);
        QCOMPARE(r.settings->tracking.roi_size_um.value_or(-1.0), 30.0);
        QCOMPARE(QString::fromStdString(r.settings->source.spec),
                 QStringLiteral("file:/data/run7.avi"));
    }

    void aDamagedEntryIsReportedAndIgnored() {
        QSettings().setValue("session/settings_json", R"({"control": {"no_such_knob": 1}})");
        const RecalledSession r = recallSession();
        QVERIFY(!r.settings.has_value());
        QVERIFY2(r.problem.find("no_such_knob") != std::string::npos, r.problem.c_str());
    }

  private:
    QTemporaryDir settings_dir_;
};

QTEST_MAIN(LastSessionTest)
#include "LastSessionTest.moc"
