#pragma once
// Six horizontal bars, one per coil: the commanded current as a filled bar from zero, the
// measured current as a tick, both against the coil's limit. Painted, not six progress bars,
// so negative currents read naturally (left of zero).

#include <QWidget>

#include "microsteer/core/Coils.h"

namespace microsteer::ui {

class CurrentBars : public QWidget {
    Q_OBJECT
  public:
    explicit CurrentBars(QWidget* parent = nullptr);
    void setCurrents(const CoilCurrents_A& commanded_A, const CoilCurrents_A& measured_A);
    void setLimit_A(double limit_A);
    QSize sizeHint() const override;

  protected:
    void paintEvent(QPaintEvent* event) override;

  private:
    CoilCurrents_A commanded_A_{};
    CoilCurrents_A measured_A_{};
    double limit_A_{2.0};
};

}  // namespace microsteer::ui
