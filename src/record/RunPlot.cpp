// plotRun: three time-series panels drawn with OpenCV imgproc (no GUI toolkit).

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "microsteer/record/RunAnalysis.h"
#include "microsteer/record/Snapshot.h"

namespace microsteer::record {

namespace {

constexpr int kWidth = 1000;
constexpr int kPanelHeight = 280;
constexpr int kLeft = 80, kRight = 20, kTop = 30, kBottom = 40;
const cv::Scalar kInk{40, 40, 40};
const cv::Scalar kGrid{225, 225, 225};

struct Series {
    const std::vector<double>* values;
    cv::Scalar colour;
    std::string name;
};

// 1, 2, 5 x 10^n: a tick step giving about `ticks` intervals over `range`.
double niceStep(double range, int ticks) {
    const double raw = range / ticks;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (m * decade >= raw)
            return m * decade;
    }
    return 10.0 * decade;
}

std::string label(double v, double step) {
    char buf[32];
    std::snprintf(buf, sizeof buf, step >= 1.0 ? "%.0f" : (step >= 0.1 ? "%.1f" : "%.2f"), v);
    return buf;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45) {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, kInk, 1, cv::LINE_AA);
}

void drawPanel(cv::Mat& img, int top, const std::vector<double>& t,
               const std::vector<Series>& series, const std::string& title,
               const std::string& y_label) {
    const cv::Rect area(kLeft, top + kTop, kWidth - kLeft - kRight, kPanelHeight - kTop - kBottom);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& s : series) {
        for (double v : *s.values) {
            if (std::isfinite(v)) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        }
    }
    if (!std::isfinite(lo)) {
        lo = 0.0;
        hi = 1.0;
    }
    if (hi - lo < 1e-9) {
        lo -= 1.0;
        hi += 1.0;
    }
    const double t0 = t.front();
    const double t1 = std::max(t.back(), t0 + 1e-6);
    const double ystep = niceStep(hi - lo, 5);
    lo = std::floor(lo / ystep) * ystep;
    hi = std::ceil(hi / ystep) * ystep;
    const double xstep = niceStep(t1 - t0, 8);
    auto X = [&](double v) { return area.x + (v - t0) / (t1 - t0) * area.width; };
    auto Y = [&](double v) { return area.y + area.height - (v - lo) / (hi - lo) * area.height; };

    for (double v = lo; v <= hi + ystep * 0.01; v += ystep) {
        const int y = static_cast<int>(std::lround(Y(v)));
        cv::line(img, {area.x, y}, {area.x + area.width, y}, kGrid, 1);
        cv::line(img, {area.x - 5, y}, {area.x, y}, kInk, 1);
        text(img, label(v, ystep), {5, y + 5});
    }
    for (double v = std::ceil(t0 / xstep) * xstep; v <= t1 + xstep * 0.01; v += xstep) {
        const int x = static_cast<int>(std::lround(X(v)));
        cv::line(img, {x, area.y}, {x, area.y + area.height}, kGrid, 1);
        cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 5}, kInk, 1);
        text(img, label(v, xstep), {x - 10, area.y + area.height + 20});
    }
    cv::rectangle(img, area, kInk, 1);
    text(img, title + "   [" + y_label + "]", {area.x, top + 20}, 0.55);
    text(img, "t [s]", {area.x + area.width - 40, area.y + area.height + 35});

    int legend_x = area.x + area.width - 10;
    for (const auto& s : series) {
        std::vector<cv::Point> run;
        auto flush = [&] {
            if (run.size() >= 2)
                cv::polylines(img, run, false, s.colour, 2, cv::LINE_AA);
            run.clear();
        };
        for (std::size_t i = 0; i < t.size() && i < s.values->size(); ++i) {
            const double v = (*s.values)[i];
            if (!std::isfinite(v) || !std::isfinite(t[i])) {
                flush();
                continue;
            }
            run.emplace_back(static_cast<int>(std::lround(X(t[i]))),
                             static_cast<int>(std::lround(Y(v))));
        }
        flush();
        int baseline = 0;
        const int w = cv::getTextSize(s.name, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &baseline).width;
        legend_x -= w + 30;
        cv::line(img, {legend_x, top + 15}, {legend_x + 20, top + 15}, s.colour, 2, cv::LINE_AA);
        text(img, s.name, {legend_x + 24, top + 20});
    }
}

}  // namespace

Result<void> plotRun(const RunMetrics& m, const std::filesystem::path& png) {
    const RunSeries& s = m.series;
    if (s.t_s.empty()) {
        return makeError(ErrorCategory::InvalidArgument, "nothing to plot: the run has no rows");
    }
    cv::Mat img(3 * kPanelHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
    std::vector<double> confidence_pct(s.offset_confidence.size());
    std::transform(s.offset_confidence.begin(), s.offset_confidence.end(), confidence_pct.begin(),
                   [](double c) { return c * 100.0; });
    drawPanel(img, 0, s.t_s,
              {{&s.distance_to_goal_um, {200, 80, 0}, "distance to goal"},
               {&s.cross_track_um, {0, 0, 200}, "cross-track error"}},
              "Distance", "um");
    drawPanel(img, kPanelHeight, s.t_s, {{&s.speed_um_s, {0, 140, 0}, "speed"}}, "Speed", "um/s");
    drawPanel(img, 2 * kPanelHeight, s.t_s,
              {{&s.offset_deg, {160, 0, 160}, "offset estimate [deg]"},
               {&confidence_pct, {0, 150, 230}, "confidence [%]"}},
              "Offset estimate", "deg, %");
    return saveSnapshotPng(img, png);
}

}  // namespace microsteer::record
