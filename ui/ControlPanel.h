#pragma once
// The Control dock: the steering controller's tunables an operator changes during a session,
// plus Arm and Disarm. Every edit is sent to the loop at once as a whole ControllerSettings
// (the loop applies it at its next frame); the fields the panel does not show keep the values
// the loop has.

#include <QWidget>

#include "LoopPort.h"
#include "microsteer/control/ControllerSettings.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QSpinBox;
class QVBoxLayout;

namespace microsteer::ui {

class ControlPanel : public QWidget {
    Q_OBJECT
  public:
    explicit ControlPanel(LoopPort& loop, QWidget* parent = nullptr);

    // Shows these settings without sending them back to the loop (after an import).
    void setSettings(const control::ControllerSettings& settings);
    // The settings as the widgets show them.
    control::ControllerSettings settings() const;
    // The line under Arm: what Arm needs that is missing, or that it is armed (the window
    // derives it from the snapshot; a refused Arm says the same on the status bar).
    void showReadiness(const QString& text);
    // The gamepad's status line under it (hidden until the window starts a gamepad).
    void showGamepad(const QString& text, const QString& tooltip);
    // The field mode selector and its parameters (manual compass, rolling, scripts).
    class FieldModeBox& fieldModes() {
        return *field_modes_;
    }

  signals:
    void armRequested();
    void disarmRequested();

  private:
    void addControllerRows(QFormLayout* form);
    void addPathRows(QFormLayout* form);
    void addArmRow(QVBoxLayout* layout);
    void connectEdits();
    void apply();
    void updateEnabled();

    LoopPort& loop_;
    // Fields without a widget: the values are kept as they came.
    control::ControllerSettings base_;
    bool updating_{false};

    QComboBox* mode_{nullptr};
    QSpinBox* paper_n_{nullptr};
    QDoubleSpinBox* velocity_window_s_{nullptr};
    QCheckBox* adaptive_n_{nullptr};
    QDoubleSpinBox* arrival_um_{nullptr};
    QDoubleSpinBox* node_spacing_um_{nullptr};
    QComboBox* following_{nullptr};
    QDoubleSpinBox* lookahead_um_{nullptr};
    QDoubleSpinBox* field_mT_{nullptr};
    QComboBox* end_of_path_{nullptr};
    QCheckBox* planner_{nullptr};
    QLabel* readiness_{nullptr};
    QLabel* gamepad_{nullptr};
    class FieldModeBox* field_modes_{nullptr};
};

}  // namespace microsteer::ui
