#include "CurrentBars.h"

#include <QPainter>

#include <algorithm>
#include <array>

namespace microsteer::ui {
namespace {
const std::array<const char*, kCoilCount> kCoilNames{"+X", "−X", "+Y", "−Y", "+Z", "−Z"};
}

CurrentBars::CurrentBars(QWidget* parent) : QWidget(parent) {
    setMinimumHeight(130);
    setToolTip(tr("Coil currents: bar = commanded, white tick = measured by the amplifier"));
}

QSize CurrentBars::sizeHint() const {
    return {260, 150};
}

void CurrentBars::setCurrents(const CoilCurrents_A& commanded_A, const CoilCurrents_A& measured_A) {
    if (commanded_A == commanded_A_ && measured_A == measured_A_) {
        return;
    }
    commanded_A_ = commanded_A;
    measured_A_ = measured_A;
    update();
}

void CurrentBars::setLimit_A(double limit_A) {
    limit_A_ = std::max(limit_A, 1e-3);
    update();
}

void CurrentBars::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing, true);
    const QFontMetrics fm(font());
    const int label_w = fm.horizontalAdvance("−X") + 8;
    const int value_w = fm.horizontalAdvance("−0.000 A") + 8;
    const int row_h = height() / static_cast<int>(kCoilCount);
    const int bar_x = label_w;
    const int bar_w = std::max(20, width() - label_w - value_w);
    const double half = bar_w / 2.0;
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        const int y = static_cast<int>(i) * row_h;
        const QRect track(bar_x, y + 4, bar_w, row_h - 8);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(40, 44, 52));
        p.drawRoundedRect(track, 2, 2);
        const double centre = bar_x + half;
        const double c = std::clamp(commanded_A_[i] / limit_A_, -1.0, 1.0);
        const QRectF fill = c >= 0
                                ? QRectF(centre, track.top(), c * half, track.height())
                                : QRectF(centre + c * half, track.top(), -c * half, track.height());
        p.setBrush(std::abs(c) > 0.95 ? QColor(230, 90, 60) : QColor(70, 160, 230));
        p.drawRect(fill);
        const double m = std::clamp(measured_A_[i] / limit_A_, -1.0, 1.0);
        p.setPen(QPen(QColor(245, 245, 245), 2));
        p.drawLine(QPointF(centre + m * half, track.top() - 2),
                   QPointF(centre + m * half, track.bottom() + 2));
        p.setPen(QColor(120, 125, 135));
        p.drawLine(QPointF(centre, track.top()), QPointF(centre, track.bottom()));
        p.setPen(palette().color(QPalette::WindowText));
        p.drawText(QRect(0, y, label_w - 4, row_h), Qt::AlignRight | Qt::AlignVCenter,
                   QString::fromUtf8(kCoilNames[i]));
        p.drawText(QRect(bar_x + bar_w + 4, y, value_w, row_h), Qt::AlignLeft | Qt::AlignVCenter,
                   QString::asprintf("%+.3f A", commanded_A_[i]));
    }
}

}  // namespace microsteer::ui
