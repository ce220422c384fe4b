// The window on a fake loop: frames are shown, gestures become the right loop commands at
// any zoom and pan, Space stops from anywhere, overlays land where the scene says.
#include <QAction>
#include <QLabel>
#include <QMouseEvent>
#include <QStandardPaths>
#include <QtTest>

#include "FakeLoop.h"
#include "MainWindow.h"
#include "VideoView.h"

using namespace microsteer;
using namespace microsteer::ui;
using microsteer::ui::test::FakeLoop;
using microsteer::ui::test::makeSnapshot;

namespace {

void sendMouse(QWidget* w, QEvent::Type type, QPointF pos, Qt::MouseButton button,
               Qt::MouseButtons buttons) {
    QMouseEvent e(type, pos, w->mapToGlobal(pos), button, buttons, Qt::NoModifier);
    QApplication::sendEvent(w, &e);
}

void sendWheel(QWidget* w, QPointF pos, int delta) {
    QWheelEvent e(pos, w->mapToGlobal(pos), QPoint(), QPoint(0, delta), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(w, &e);
}

void middleDrag(QWidget* w, QPointF from, QPointF to) {
    sendMouse(w, QEvent::MouseButtonPress, from, Qt::MiddleButton, Qt::MiddleButton);
    sendMouse(w, QEvent::MouseMove, (from + to) / 2, Qt::NoButton, Qt::MiddleButton);
    sendMouse(w, QEvent::MouseMove, to, Qt::NoButton, Qt::MiddleButton);
    sendMouse(w, QEvent::MouseButtonRelease, to, Qt::MiddleButton, Qt::NoButton);
}

const std::vector<PixelVec> kBeads{{100.0, 120.0}, {400.0, 300.0}, {560.0, 80.0}};

}  // namespace

class MainWindowTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void init() {
        loop_ = std::make_unique<FakeLoop>();
        loop_->snapshot = makeSnapshot(kBeads);
        window_ = std::make_unique<MainWindow>(*loop_, nullptr);
        window_->resize(1200, 800);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        window_->refresh();
        view()->fitToWindow();
    }
    void cleanup() { window_.reset(); }

    void showsTheFrame() {
        const QImage grab = view()->grab().toImage();
        // A bead's centre is dark (20), the frame around it mid-grey (160), and the view's
        // background outside the frame near-black: allow 25 grey levels for smoothing.
        const QPoint bead = view()->transform().toWidget(kBeads[1]).toPoint();
        const QPoint beside =
            view()->transform().toWidget(PixelVec{kBeads[1].x + 40, kBeads[1].y}).toPoint();
        QVERIFY2(qGray(grab.pixel(bead)) < 45, "bead centre should be dark");
        QVERIFY2(std::abs(qGray(grab.pixel(beside)) - 160) < 25, "frame should be mid-grey");
    }

    void clickSelectsTheRobotAtAnyZoomAndPan() {
        struct Step {
            int wheel;
            QPointF pan;
        };
        const Step steps[] = {{0, {}}, {240, {}}, {360, {-150, 80}}, {-600, {60, -40}}};
        for (const Step& s : steps) {
            if (s.wheel != 0)
                sendWheel(view(), QPointF(view()->width() / 3.0, 200), s.wheel);
            if (!s.pan.isNull())
                middleDrag(view(), QPointF(300, 300), QPointF(300, 300) + s.pan);
            for (const PixelVec& bead : kBeads) {
                // Aim 3 screen px off the centre: a real click is never exact.
                const QPointF at = view()->transform().toWidget(bead) + QPointF(3, -2);
                if (!view()->rect().contains(at.toPoint()))
                    continue;
                loop_->selected_px.reset();
                QTest::mouseClick(view(), Qt::LeftButton, {}, at.toPoint());
                QVERIFY(loop_->selected_px.has_value());
                QCOMPARE(loop_->selected_px->x, bead.x);
                QCOMPARE(loop_->selected_px->y, bead.y);
            }
        }
    }

    void clickOnNothingClearsTheSelection() {
        const QPointF empty = view()->transform().toWidget(PixelVec{300.0, 420.0});
        QTest::mouseClick(view(), Qt::LeftButton, {}, empty.toPoint());
        QCOMPARE(loop_->clear_selection_count, 1);
        QVERIFY(!loop_->selected_px.has_value());
    }

    void rightClickSetsTheTargetInMicrometres() {
        sendWheel(view(), QPointF(500, 300), 240);
        const PixelVec where{250.0, 330.0};
        const QPointF at = view()->transform().toWidget(where);
        sendMouse(view(), QEvent::MouseButtonPress, at, Qt::RightButton, Qt::RightButton);
        sendMouse(view(), QEvent::MouseButtonRelease, at, Qt::RightButton, Qt::NoButton);
        QVERIFY(loop_->target.has_value());
        // 0.5 µm/px, 480 rows: lab x = 250*0.5, lab y = (479-330)*0.5. A widget point maps to
        // the image to 1/scale px; allow one pixel (0.5 µm).
        QVERIFY(std::abs(loop_->target->x - 125.0) < 0.5);
        QVERIFY(std::abs(loop_->target->y - 74.5) < 0.5);
    }

    void rightDragDrawsAPathEscCancels() {
        const auto widgetAt = [&](double x, double y) {
            return view()->transform().toWidget(PixelVec{x, y});
        };
        sendMouse(view(), QEvent::MouseButtonPress, widgetAt(100, 400), Qt::RightButton,
                  Qt::RightButton);
        for (int i = 1; i <= 20; ++i) {
            sendMouse(view(), QEvent::MouseMove, widgetAt(100 + 20 * i, 400), Qt::NoButton,
                      Qt::RightButton);
        }
        QVERIFY(view()->drawing_px().size() > 5);  // shown while drawing
        sendMouse(view(), QEvent::MouseButtonRelease, widgetAt(500, 400), Qt::RightButton,
                  Qt::NoButton);
        QVERIFY(loop_->path.size() > 5);
        QVERIFY(!loop_->target.has_value());
        // Straight along image x at row 400: lab y constant, lab x from 50 to 250 µm.
        QVERIFY(std::abs(loop_->path.front().x - 50.0) < 1.0);
        QVERIFY(std::abs(loop_->path.back().x - 250.0) < 1.0);
        for (const LabVec_um& p : loop_->path)
            QVERIFY(std::abs(p.y - 39.5) < 1.0);

        loop_->path.clear();
        sendMouse(view(), QEvent::MouseButtonPress, widgetAt(100, 100), Qt::RightButton,
                  Qt::RightButton);
        for (int i = 1; i <= 10; ++i) {
            sendMouse(view(), QEvent::MouseMove, widgetAt(100 + 20 * i, 100), Qt::NoButton,
                      Qt::RightButton);
        }
        QTest::keyClick(view(), Qt::Key_Escape);
        QVERIFY(view()->drawing_px().empty());
        sendMouse(view(), QEvent::MouseButtonRelease, widgetAt(300, 100), Qt::RightButton,
                  Qt::NoButton);
        QVERIFY(loop_->path.empty());
        QVERIFY(!loop_->target.has_value());
    }

    // Zoomed out, a stroke that runs past the picture's right edge follows the edge: every
    // node lies in the image, and the last one on its last column.
    void aPathDrawnPastTheEdgeFollowsTheEdge() {
        sendWheel(view(), QPointF(view()->width() / 2.0, view()->height() / 2.0), -600);
        const auto widgetAt = [&](double x, double y) {
            return view()->transform().toWidget(PixelVec{x, y});
        };
        QVERIFY2(view()->rect().contains(widgetAt(760, 300).toPoint()),
                 "zoomed out, the view must show room beyond the image's right edge");
        loop_->path.clear();
        sendMouse(view(), QEvent::MouseButtonPress, widgetAt(400, 300), Qt::RightButton,
                  Qt::RightButton);
        for (int i = 1; i <= 18; ++i)
            sendMouse(view(), QEvent::MouseMove, widgetAt(400 + 20 * i, 300), Qt::NoButton,
                      Qt::RightButton);
        sendMouse(view(), QEvent::MouseButtonRelease, widgetAt(760, 300), Qt::RightButton,
                  Qt::NoButton);
        QVERIFY(loop_->path.size() > 3);
        // 640 columns at 0.5 um/px: the last column is lab x 319.5 um.
        for (const LabVec_um& p : loop_->path)
            QVERIFY2(p.x <= 319.5 + 1e-9, qPrintable(QString::number(p.x)));
        QVERIFY(std::abs(loop_->path.back().x - 319.5) < 1e-9);
        QVERIFY(std::abs(loop_->path.front().x - 200.0) < 1.0);
    }

    void deleteClearsTheGoal() {
        view()->setFocus();
        QTest::keyClick(view(), Qt::Key_Delete);
        QCOMPARE(loop_->clear_goal_count, 1);
    }

    void spaceStopsFromAnywhere() {
        window_->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(window_.get()));
        loop_->armed = true;
        window_->armAction()->trigger();
        QVERIFY(loop_->armed);
        // Focus on a dock's widget, not the view: Space still stops.
        QWidget* other = window_->findChild<QWidget*>("robotLabel");
        QVERIFY(other != nullptr);
        QTest::keyClick(other, Qt::Key_Space);
        QCOMPARE(loop_->emergency_stop_count, 1);
        QVERIFY(!loop_->armed);
        QTest::keyClick(view(), Qt::Key_Space);
        QCOMPARE(loop_->emergency_stop_count, 2);
    }

    void closingStopsTheLoop() {
        window_->close();
        QVERIFY(loop_->stop_count >= 1);
    }

    void simulationBadgeIsShown() {
        auto* badge = window_->findChild<QWidget*>("badge");
        QVERIFY(badge != nullptr);
        QTRY_VERIFY(badge->isVisible());
    }

    void theLatencyLabelSaysHowTheLoopIsScheduled() {
        auto snapshot = std::make_shared<pipeline::LoopSnapshot>(*loop_->snapshot);
        snapshot->scheduling = "loop thread: real-time priority (SCHED_FIFO 20)";
        snapshot->statistics.latency_ms_p99 = 0.42;
        loop_->snapshot = snapshot;
        window_->refresh();
        auto* label = window_->findChild<QLabel*>("fpsLabel");
        QVERIFY(label);
        QVERIFY2(label->toolTip().contains("SCHED_FIFO 20"), qPrintable(label->toolTip()));
        QVERIFY2(label->toolTip().contains("p99 0.42 ms"), qPrintable(label->toolTip()));
    }

  private:
    VideoView* view() const { return window_->videoView(); }
    std::unique_ptr<FakeLoop> loop_;
    std::unique_ptr<MainWindow> window_;
};

QTEST_MAIN(MainWindowTest)
#include "MainWindowTest.moc"
