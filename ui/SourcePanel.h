#pragma once
// The Source dock: where frames come from (the simulated microscope with its world, an OpenCV
// camera, a GenICam camera, a video file, an image sequence), its frame rate and scale, and
// for GenICam the exposure, gain and ROI requested at open. Nothing changes until Start,
// which restarts the loop on the new source (coils to zero first); Stop ends the loop.
// Failures are reported through failed(), never a dialog; the loop then stays stopped.

#include <QWidget>

#include <array>
#include <string>
#include <thread>
#include <vector>

#include "LoopPort.h"
#include "SourceChoice.h"
#include "microsteer/camera/GenicamDeviceInfo.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QStackedWidget;
class QVBoxLayout;

namespace microsteer::ui {

class SourcePanel : public QWidget {
    Q_OBJECT
  public:
    explicit SourcePanel(LoopPort& loop, QWidget* parent = nullptr);
    ~SourcePanel() override;

    // Shows these settings without restarting (at start-up, after an import).
    void setSettings(const pipeline::PipelineSettings& settings);
    // `base` with the source and simulated-world fields as the widgets show them.
    pipeline::PipelineSettings settingsFrom(pipeline::PipelineSettings base) const;
    SourceChoice choice() const;

    // Asks the port to restart the loop on the chosen source (the port's worker opens it; the
    // window shows the progress and the outcome through showStatus).
    void start();
    // Asks the port to end the loop: coils to zero, source closed.
    void stop();
    // While devices open: Start waits (the window offers Cancel).
    void setBusy(bool busy);
    // Lists the GenICam cameras again (in the background: GigE discovery takes a second).
    void refreshDevices();
    // Lists the V4L2 video devices again (instant: read from sysfs).
    void refreshVideoDevices();
    // What the running source says about itself (for a camera: the values it took).
    void showSourceDescription(const std::string& description);
    // A line under the buttons: the loop's state as the port reports it (LoopStatus).
    void showStatus(const QString& text);

  signals:
    void devicesRefreshed();

  private:
    void buildKindRow(QFormLayout* top);
    void buildCommonRows(QVBoxLayout* layout);
    void buildStartStopRow(QVBoxLayout* layout);
    void buildStatusLabels(QVBoxLayout* layout);
    void connectControls();
    void buildSimulatedPage(QStackedWidget* pages);
    void buildCameraPage(QStackedWidget* pages);
    void buildGenicamPage(QStackedWidget* pages);
    void buildVideoPage(QStackedWidget* pages);
    void buildImagesPage(QStackedWidget* pages);
    void buildOtherPage(QStackedWidget* pages);
    void onKindChanged();
    void showGenicamDevices(const std::vector<camera::GenicamDeviceInfo>& devices);
    void updateEnabled();
    void fitPages();
    void restoreValues();
    void saveValues() const;
    SourceKind kind() const;

    LoopPort& loop_;
    // The frame-rate and scale boxes serve every kind; each kind keeps its own values.
    struct RateAndScale {
        double fps{0.0};
        double um_per_px{0.345};
    };
    std::array<RateAndScale, 6> rates_{};
    SourceKind shown_kind_{SourceKind::Simulated};
    bool scanned_{false};
    std::jthread scan_;

    QComboBox* kind_{nullptr};
    QStackedWidget* pages_{nullptr};
    // Simulated world
    QSpinBox* bead_count_{nullptr};
    QDoubleSpinBox* speed_um_s_{nullptr};
    QCheckBox* random_offset_{nullptr};
    QDoubleSpinBox* offset_deg_{nullptr};
    QDoubleSpinBox* noise_scale_{nullptr};
    QSpinBox* seed_{nullptr};
    QCheckBox* chamber_walls_{nullptr};
    QDoubleSpinBox* chamber_margin_um_{nullptr};
    // Cameras and files
    QComboBox* camera_list_{nullptr};
    QSpinBox* camera_index_{nullptr};
    QComboBox* genicam_device_{nullptr};
    QPushButton* refresh_{nullptr};
    QCheckBox* set_exposure_{nullptr};
    QDoubleSpinBox* exposure_us_{nullptr};
    QCheckBox* set_gain_{nullptr};
    QDoubleSpinBox* gain_dB_{nullptr};
    QCheckBox* set_roi_{nullptr};
    QSpinBox* roi_x_{nullptr};
    QSpinBox* roi_y_{nullptr};
    QSpinBox* roi_w_{nullptr};
    QSpinBox* roi_h_{nullptr};
    QLineEdit* video_path_{nullptr};
    QLineEdit* image_pattern_{nullptr};
    QLineEdit* other_spec_{nullptr};
    // Every kind
    QDoubleSpinBox* fps_{nullptr};
    QDoubleSpinBox* um_per_px_{nullptr};
    QPushButton* start_{nullptr};
    QPushButton* stop_{nullptr};
    QLabel* status_{nullptr};
    QLabel* description_{nullptr};
};

}  // namespace microsteer::ui
