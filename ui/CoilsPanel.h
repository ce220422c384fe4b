#pragma once
// The Coils dock: which amplifier (simulated coils, a serial port, a USB device) with a list
// of what is plugged in, the wire protocol, the current and slew limits, and Connect, which
// restarts the loop on them (coils to zero first). Below: the six current bars, the amplifier
// status line and the big STOP button. Failures go out through failed(), never a dialog.

#include <QWidget>

#include <array>
#include <utility>
#include <vector>

#include "CoilBackendChoice.h"
#include "LoopPort.h"

class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QVBoxLayout;

namespace microsteer::ui {

class CurrentBars;

class CoilsPanel : public QWidget {
    Q_OBJECT
  public:
    explicit CoilsPanel(LoopPort& loop, QWidget* parent = nullptr);
    ~CoilsPanel() override;

    // Shows these settings without reconnecting (at start-up, after an import).
    void setSettings(const pipeline::CoilSettings& settings);
    // `base` with the backend, protocol and limits as the widgets show them.
    pipeline::CoilSettings settingsFrom(pipeline::CoilSettings base) const;
    CoilBackendChoice choice() const;

    // Asks the port to restart the loop on the chosen amplifier (its worker opens it).
    void connectCoils();
    // The line under Connect: what the coils are connected to, as the port reports it.
    void showConnection(const QString& text);
    // While devices open: Connect waits (the window offers Cancel).
    void setBusy(bool busy);
    // Lists the serial ports and USB devices again.
    void refreshDevices();

    CurrentBars* bars() const { return bars_; }
    QLabel* statusLabel() const { return status_; }

  signals:
    void stopRequested();

  private:
    void addAmplifierRows(QFormLayout* form);
    void addLimitRows(QFormLayout* form);
    void addConnectRow(QVBoxLayout* layout);
    void addCurrentsAndStop(QVBoxLayout* layout);
    void onBackendChanged();
    void fillDevices();
    void saveValues() const;

    LoopPort& loop_;
    bool scanned_{false};
    // What was typed or picked per backend, so switching back and forth keeps it.
    QString serial_port_;
    QString usb_device_;
    // The last scan: what the device list offers per backend (text, tooltip).
    std::vector<std::pair<QString, QString>> ports_;
    std::vector<std::pair<QString, QString>> usb_;
    QString usb_note_;
    CoilBackend shown_backend_{CoilBackend::Simulated};

    QComboBox* backend_{nullptr};
    QComboBox* device_{nullptr};
    QPushButton* refresh_{nullptr};
    QComboBox* protocol_{nullptr};
    std::array<QDoubleSpinBox*, kCoilCount> max_abs_A_{};
    QDoubleSpinBox* max_slew_A_per_s_{nullptr};
    QPushButton* connect_{nullptr};
    QLabel* connect_status_{nullptr};  // what the coils are connected to (the port's state)
    QLabel* scan_status_{nullptr};     // what the last Refresh found
    CurrentBars* bars_{nullptr};
    QLabel* status_{nullptr};
};

}  // namespace microsteer::ui
