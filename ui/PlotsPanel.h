#pragma once
// The last 30 s of the loop, one tab per quantity: distance to target, speed, heading error,
// offset estimate (with its confidence), coil currents. Fed one telemetry sample per
// snapshot; redraws at a few hertz so plotting never competes with the video.

#include <QElapsedTimer>
#include <QWidget>

#include <array>
#include <deque>

#include "microsteer/core/Telemetry.h"

class QChart;
class QLineSeries;
class QValueAxis;
class QTabWidget;

namespace microsteer::ui {

class PlotsPanel : public QWidget {
    Q_OBJECT
  public:
    explicit PlotsPanel(QWidget* parent = nullptr);
    void addSample(const TelemetrySample& sample);
    static constexpr double kWindow_s = 30.0;

  private:
    struct Plot {
        QChart* chart{nullptr};
        QValueAxis* x{nullptr};
        QValueAxis* y{nullptr};
        std::vector<QLineSeries*> series;
    };
    Plot makePlot(const QString& title, const QString& unit, const QStringList& names);
    void redraw();

    QTabWidget* tabs_{nullptr};
    std::array<Plot, 5> plots_;
    struct Row {
        double t_s;
        std::array<double, 5 + kCoilCount> v;
    };
    std::deque<Row> rows_;
    QElapsedTimer since_redraw_;
};

}  // namespace microsteer::ui
