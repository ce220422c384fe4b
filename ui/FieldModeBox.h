#pragma once
// The field mode part of the Control dock: which mode the loop runs (closed loop, manual,
// rolling, closed-loop rolling, scripted) and each mode's parameters. Every change is sent to
// the loop at once (LoopPort::applyFieldMode); a script is read here, on the GUI thread,
// before the loop gets it, and a file that does not parse is refused with its message.

#include <QWidget>

#include <memory>

#include "LoopPort.h"
#include "microsteer/pipeline/FieldModeSettings.h"
#include "microsteer/pipeline/FieldScript.h"

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QStackedWidget;

namespace microsteer::ui {

class CompassWidget;

class FieldModeBox : public QWidget {
    Q_OBJECT
  public:
    explicit FieldModeBox(LoopPort& loop, QWidget* parent = nullptr);

    // Shows these settings without sending them (after an import).
    void setSettings(const pipeline::FieldModeSettings& settings);
    pipeline::FieldModeSettings settings() const;
    // Reads a script and, when it parses, plays it in scripted mode; false and the message
    // on the panel when it does not. (The Open button asks for the file, then calls this.)
    bool loadScript(const QString& path);
    bool hasScript() const { return script_ != nullptr; }
    bool manualMode() const;
    // In manual mode: points the field there (counter-clockwise from +x, y up) as a turn of
    // the compass does: the compass shows it and the loop gets it. False in any other mode
    // (nothing changes).
    bool pointManualField(double direction_deg);

  private:
    void buildModeRow(QFormLayout* top);
    void buildClosedLoopPage();
    void buildManualPage();
    void buildRollingPage();
    void buildScriptPage();
    void connectEdits();
    void apply();
    void chooseScript();
    void updatePages();

    LoopPort& loop_;
    pipeline::FieldModeSettings base_;
    std::shared_ptr<const pipeline::FieldScript> script_;
    bool updating_{false};

    QComboBox* mode_{nullptr};
    QStackedWidget* pages_{nullptr};
    CompassWidget* compass_{nullptr};
    QDoubleSpinBox* manual_mT_{nullptr};
    QDoubleSpinBox* manual_z_mT_{nullptr};
    QDoubleSpinBox* amplitude_mT_{nullptr};
    QDoubleSpinBox* frequency_Hz_{nullptr};
    QDoubleSpinBox* alpha_deg_{nullptr};
    QDoubleSpinBox* gamma_deg_{nullptr};
    QDoubleSpinBox* psi_deg_{nullptr};
    QLabel* rolling_note_{nullptr};
    QLabel* script_label_{nullptr};
};

}  // namespace microsteer::ui
