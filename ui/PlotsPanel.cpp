#include "PlotsPanel.h"

#include <QChart>
#include <QChartView>
#include <QLineSeries>
#include <QTabWidget>
#include <QVBoxLayout>
#include <QValueAxis>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace microsteer::ui {
namespace {
// Redraw period: the eye cannot follow a 30 s plot faster, and Qt Charts is not cheap.
constexpr qint64 kRedrawPeriod_ms = 200;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double headingError_deg(const TelemetrySample& s) {
    const LabVec_um to_target = s.target_um - s.robot_um;
    if (!s.has_target || s.velocity_um_s.norm() < 1e-9 || to_target.norm() < 1e-9) {
        return kNaN;
    }
    return std::atan2(s.velocity_um_s.cross(to_target), s.velocity_um_s.dot(to_target)) * 180.0 /
           std::numbers::pi;
}
}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent) : QWidget(parent) {
    tabs_ = new QTabWidget(this);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(tabs_);
    plots_[0] = makePlot(tr("Distance"), tr("µm"), {tr("distance to goal")});
    plots_[1] = makePlot(tr("Speed"), tr("µm/s"), {tr("speed")});
    plots_[2] = makePlot(tr("Heading error"), tr("deg"), {tr("heading error")});
    plots_[3] =
        makePlot(tr("Offset"), tr("deg / %"), {tr("offset estimate (deg)"), tr("confidence (%)")});
    plots_[4] = makePlot(tr("Currents"), tr("A"), {"+X", "−X", "+Y", "−Y", "+Z", "−Z"});
    since_redraw_.start();
}

PlotsPanel::Plot PlotsPanel::makePlot(const QString& title, const QString& unit,
                                      const QStringList& names) {
    Plot plot;
    plot.chart = new QChart;
    plot.chart->setTheme(QChart::ChartThemeDark);
    plot.chart->setBackgroundRoundness(0);
    plot.chart->setMargins(QMargins(2, 2, 2, 2));
    plot.chart->legend()->setVisible(names.size() > 1);
    plot.chart->legend()->setAlignment(Qt::AlignTop);
    plot.x = new QValueAxis;
    plot.x->setTitleText(tr("time (s)"));
    plot.x->setLabelFormat("%.0f");
    plot.y = new QValueAxis;
    plot.y->setTitleText(unit);
    plot.chart->addAxis(plot.x, Qt::AlignBottom);
    plot.chart->addAxis(plot.y, Qt::AlignLeft);
    for (const QString& name : names) {
        auto* series = new QLineSeries;
        series->setName(name);
        series->setUseOpenGL(false);
        plot.chart->addSeries(series);
        series->attachAxis(plot.x);
        series->attachAxis(plot.y);
        plot.series.push_back(series);
    }
    auto* view = new QChartView(plot.chart);
    view->setRenderHint(QPainter::Antialiasing);
    tabs_->addTab(view, title);
    return plot;
}

void PlotsPanel::addSample(const TelemetrySample& s) {
    if (!rows_.empty() && s.t_s < rows_.back().t_s) {
        rows_.clear();  // a new session restarted the clock
    }
    Row row{s.t_s, {}};
    const bool tracking =
        s.track_state == RobotTrackState::Tracking || s.track_state == RobotTrackState::Coasting;
    row.v[0] = tracking && s.has_target ? s.distance_to_goal_um : kNaN;
    row.v[1] = tracking ? s.velocity_um_s.norm() : kNaN;
    row.v[2] = tracking ? headingError_deg(s) : kNaN;
    row.v[3] = tracking ? s.offset_estimate_rad * 180.0 / std::numbers::pi : kNaN;
    row.v[4] = tracking ? 100.0 * s.offset_confidence : kNaN;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        row.v[5 + i] = s.currents_commanded_A[i];
    }
    rows_.push_back(row);
    while (!rows_.empty() && rows_.front().t_s < s.t_s - kWindow_s) {
        rows_.pop_front();
    }
    if (since_redraw_.elapsed() >= kRedrawPeriod_ms) {
        since_redraw_.restart();
        redraw();
    }
}

void PlotsPanel::redraw() {
    if (rows_.empty()) {
        return;
    }
    const double t1 = rows_.back().t_s;
    const double t0 = std::max(0.0, t1 - kWindow_s);
    std::size_t column = 0;
    for (Plot& plot : plots_) {
        double lo = std::numeric_limits<double>::infinity();
        double hi = -lo;
        for (QLineSeries* series : plot.series) {
            QList<QPointF> points;
            points.reserve(static_cast<qsizetype>(rows_.size()));
            for (const Row& r : rows_) {
                const double v = r.v[column];
                if (std::isfinite(v)) {
                    points.append(QPointF(r.t_s, v));
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            }
            series->replace(points);
            ++column;
        }
        plot.x->setRange(t0, std::max(t0 + kWindow_s, t1));
        if (std::isfinite(lo)) {
            const double pad = std::max(1e-3, 0.08 * (hi - lo));
            plot.y->setRange(lo - pad, hi + pad);
        }
    }
}

}  // namespace microsteer::ui
