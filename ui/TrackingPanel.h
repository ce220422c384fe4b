#pragma once
// The Tracking dock: what the blob detector looks for (polarity, threshold, accepted size) and
// how large a region the selected robot is searched in (drawn round it on the view). Every
// edit is sent to the loop at once as a whole TrackingSettings; the fields the panel does not
// show keep the values the loop has.

#include <QWidget>

#include "LoopPort.h"
#include "microsteer/pipeline/PipelineSettings.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;

namespace microsteer::ui {

class TrackingPanel : public QWidget {
    Q_OBJECT
  public:
    explicit TrackingPanel(LoopPort& loop, QWidget* parent = nullptr);

    // Shows these settings without sending them back to the loop (after an import).
    void setSettings(const pipeline::TrackingSettings& settings);
    // The settings as the widgets show them.
    pipeline::TrackingSettings settings() const;

  private:
    void apply();

    LoopPort& loop_;
    pipeline::TrackingSettings base_;
    bool updating_{false};

    QComboBox* polarity_{nullptr};
    QCheckBox* auto_threshold_{nullptr};
    QDoubleSpinBox* threshold_{nullptr};
    QDoubleSpinBox* min_diameter_um_{nullptr};
    QDoubleSpinBox* max_diameter_um_{nullptr};
    QDoubleSpinBox* search_region_um_{nullptr};
};

}  // namespace microsteer::ui
