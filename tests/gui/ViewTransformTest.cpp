// The widget <-> image mapping alone: fitting, zoom about a point, pan, round trips.
#include <QtTest>

#include "ViewTransform.h"

using microsteer::PixelVec;
using microsteer::ui::ViewTransform;

class ViewTransformTest : public QObject {
    Q_OBJECT
  private slots:
    void fitLetterboxesAndCentres() {
        ViewTransform t;
        t.fit(QSize(1280, 1024), QSize(800, 800));
        QCOMPARE(t.scale(), 800.0 / 1280.0);
        const QRectF r = t.imageRectInWidget(QSize(1280, 1024));
        QCOMPARE(r.left(), 0.0);
        QCOMPARE(r.width(), 800.0);
        QCOMPARE(r.top(), (800.0 - 640.0) / 2.0);
        // Pixel centres: the centre of pixel (0,0) is half a pixel inside the corner.
        const QPointF c = t.toWidget(PixelVec{0.0, 0.0});
        QCOMPARE(c.x(), 0.5 * t.scale());
    }
    void zoomKeepsThePointUnderTheCursor() {
        ViewTransform t;
        t.fit(QSize(640, 480), QSize(640, 480));
        const QPointF cursor(123.0, 321.0);
        const PixelVec before = t.toImage(cursor);
        t.zoomAbout(cursor, 3.0);
        const PixelVec after = t.toImage(cursor);
        // Exact arithmetic up to rounding: 1e-9 px.
        QVERIFY(std::abs(before.x - after.x) < 1e-9);
        QVERIFY(std::abs(before.y - after.y) < 1e-9);
        QCOMPARE(t.scale(), 3.0);
    }
    void zoomIsClamped() {
        ViewTransform t;
        t.zoomAbout(QPointF(0, 0), 1e6);
        QCOMPARE(t.scale(), ViewTransform::kMaxScale);
        t.zoomAbout(QPointF(0, 0), 1e-9);
        QCOMPARE(t.scale(), ViewTransform::kMinScale);
    }
    void roundTripAfterPanAndZoom() {
        ViewTransform t;
        t.fit(QSize(1280, 1024), QSize(900, 700));
        t.panBy(QPointF(37.0, -12.5));
        t.zoomAbout(QPointF(400, 300), 2.7);
        const PixelVec p{512.25, 77.75};
        const PixelVec q = t.toImage(t.toWidget(p));
        QVERIFY(std::abs(p.x - q.x) < 1e-9);
        QVERIFY(std::abs(p.y - q.y) < 1e-9);
    }
};

QTEST_APPLESS_MAIN(ViewTransformTest)
#include "ViewTransformTest.moc"
