#include "SourcePanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QStackedWidget>
#include <QVBoxLayout>

#include <algorithm>
#include <climits>
#include <utility>

#include "microsteer/camera/VideoDeviceInfo.h"
#include "microsteer/pipeline/SettingsRanges.h"
#include "microsteer/pipeline/SettingsTable.h"

namespace microsteer::ui {
namespace {

constexpr const char* kGroup = "sourcePanel/";

QDoubleSpinBox* doubleBox(QWidget* parent, const char* name, double min, double max, double step,
                          int decimals, const QString& suffix, const QString& tip) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setRange(min, max);
    box->setSingleStep(step);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    box->setToolTip(tip);
    return box;
}

QSpinBox* intBox(QWidget* parent, const char* name, int min, int max, const QString& tip) {
    auto* box = new QSpinBox(parent);
    box->setObjectName(name);
    box->setRange(min, max);
    box->setToolTip(tip);
    return box;
}

QFormLayout* pageForm(QStackedWidget* pages) {
    auto* page = new QWidget(pages);
    auto* form = new QFormLayout(page);
    form->setContentsMargins(0, 0, 0, 0);
    pages->addWidget(page);
    return form;
}

QWidget* row(QWidget* parent, std::initializer_list<QWidget*> widgets) {
    auto* box = new QWidget(parent);
    auto* layout = new QHBoxLayout(box);
    layout->setContentsMargins(0, 0, 0, 0);
    for (QWidget* w : widgets)
        layout->addWidget(w, 1);
    return box;
}

int index(SourceKind kind) {
    return static_cast<int>(kind);
}

}  // namespace

SourcePanel::SourcePanel(LoopPort& loop, QWidget* parent) : QWidget(parent), loop_(loop) {
    auto* layout = new QVBoxLayout(this);
    auto* top = new QFormLayout;
    layout->addLayout(top);
    buildKindRow(top);

    pages_ = new QStackedWidget(this);
    buildSimulatedPage(pages_);
    buildCameraPage(pages_);
    buildGenicamPage(pages_);
    buildVideoPage(pages_);
    buildImagesPage(pages_);
    buildOtherPage(pages_);
    layout->addWidget(pages_);

    buildCommonRows(layout);
    buildStartStopRow(layout);
    buildStatusLabels(layout);
    layout->addStretch(1);

    restoreValues();
    setSettings(loop_.settings());
    connectControls();
}

void SourcePanel::buildKindRow(QFormLayout* top) {
    kind_ = new QComboBox(this);
    kind_->setObjectName("sourceKind");
    // In SourceKind order: the index is the kind.
    kind_->addItem(tr("Simulated microscope"));
    kind_->addItem(tr("Camera (OpenCV)"));
    kind_->addItem(tr("GenICam camera"));
    kind_->addItem(tr("Video file"));
    kind_->addItem(tr("Image sequence"));
    kind_->addItem(tr("Other spec"));
    kind_->setToolTip(tr("Where the frames come from; press Start to switch to it"));
    top->addRow(tr("Source"), kind_);
}

void SourcePanel::buildCommonRows(QVBoxLayout* layout) {
    auto* common = new QFormLayout;
    layout->addLayout(common);
    fps_ = doubleBox(this, "sourceFps", 0.0, 1000.0, 1.0, 1, tr(" fps"),
                     tr("Frames per second: the simulated camera's rate, an image sequence's "
                        "timestamps, or the rate requested from a GenICam camera"));
    fps_->setSpecialValueText(tr("source's own"));
    common->addRow(tr("Frame rate"), fps_);
    // The settings check's own range (the box once offered 0.001, which Start then refused).
    const pipeline::SettingRange scale = *pipeline::findSettingRange("source.um_per_px");
    um_per_px_ = doubleBox(this, "umPerPx", scale.min, scale.max, 0.01, 4, tr(" µm/px"),
                           tr("Size of one image pixel in the sample: camera pixel pitch / "
                              "magnification (3.45 µm behind 10x = 0.345)"));
    common->addRow(tr("Scale"), um_per_px_);
}

void SourcePanel::buildStartStopRow(QVBoxLayout* layout) {
    auto* buttons = new QHBoxLayout;
    start_ = new QPushButton(tr("Start"), this);
    start_->setObjectName("sourceStart");
    start_->setToolTip(tr("Stop the loop (coils to zero), open this source and run again with it"));
    stop_ = new QPushButton(tr("Stop"), this);
    stop_->setObjectName("sourceStop");
    stop_->setToolTip(tr("End the loop: coils to zero, source closed"));
    for (QPushButton* b : {start_, stop_}) {
        b->setFocusPolicy(Qt::NoFocus);
        buttons->addWidget(b);
    }
    layout->addLayout(buttons);
}

void SourcePanel::buildStatusLabels(QVBoxLayout* layout) {
    status_ = new QLabel(this);
    status_->setObjectName("sourceStatus");
    status_->setWordWrap(true);
    status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(status_);
    description_ = new QLabel(this);
    description_->setObjectName("sourceDescription");
    description_->setWordWrap(true);
    description_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    description_->setStyleSheet("color:#9aa3ad");
    description_->setToolTip(
        tr("What the running source reports (for a camera: the values "
           "it actually took)"));
    layout->addWidget(description_);
}

void SourcePanel::connectControls() {
    connect(kind_, &QComboBox::currentIndexChanged, this, &SourcePanel::onKindChanged);
    // Only a user's pick scans the buses: GigE discovery takes about a second.
    connect(kind_, &QComboBox::activated, this, [this] {
        if (kind() == SourceKind::Genicam && !scanned_)
            refreshDevices();
    });
    connect(random_offset_, &QCheckBox::toggled, this, &SourcePanel::updateEnabled);
    connect(chamber_walls_, &QCheckBox::toggled, this, &SourcePanel::updateEnabled);
    for (QCheckBox* c : {set_exposure_, set_gain_, set_roi_})
        connect(c, &QCheckBox::toggled, this, &SourcePanel::updateEnabled);
    connect(refresh_, &QPushButton::clicked, this, &SourcePanel::refreshDevices);
    connect(start_, &QPushButton::clicked, this, &SourcePanel::start);
    connect(stop_, &QPushButton::clicked, this, &SourcePanel::stop);
}

SourcePanel::~SourcePanel() {
    saveValues();
    // Its result would arrive for a widget that is gone: wait for the scan, drop the result.
    if (scan_.joinable())
        scan_.join();
}

void SourcePanel::buildSimulatedPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    bead_count_ = intBox(this, "simBeads", 0, 200,
                         tr("Particles in view besides the robot: passive beads and other "
                            "swimmers (the simulation's distractor count)"));
    form->addRow(tr("Other particles"), bead_count_);
    speed_um_s_ = doubleBox(this, "simSpeed", 0.0, 100.0, 0.5, 1, tr(" µm/s"),
                            tr("Self-propulsion speed of the simulated robot"));
    form->addRow(tr("Robot speed"), speed_um_s_);
    random_offset_ = new QCheckBox(tr("random"), this);
    random_offset_->setObjectName("simRandomOffset");
    random_offset_->setToolTip(
        tr("Draw the hidden angle between magnetic moment and heading from the seed "
           "(change the seed for another draw)"));
    offset_deg_ = doubleBox(this, "simOffset", -180.0, 180.0, 5.0, 1, tr("°"),
                            tr("Angle of the magnetic moment relative to the heading: what the "
                               "adaptive controller has to estimate"));
    form->addRow(tr("Offset"), row(this, {random_offset_, offset_deg_}));
    noise_scale_ = doubleBox(this, "simNoise", 0.0, 20.0, 0.25, 2, tr(" ×"),
                             tr("Multiplies the camera's shot and read noise; 0 = noise-free"));
    form->addRow(tr("Noise"), noise_scale_);
    seed_ = intBox(this, "simSeed", 0, INT_MAX,
                   tr("Random seed of the world: the same seed gives the same run"));
    form->addRow(tr("Seed"), seed_);
    chamber_walls_ = new QCheckBox(tr("walls"), this);
    chamber_walls_->setObjectName("simChamberWalls");
    chamber_walls_->setToolTip(
        tr("A chamber inside the view that no particle crosses, as the sides of a channel: the "
           "robot stays in view"));
    chamber_margin_um_ = doubleBox(this, "simChamberMargin", 0.0, 500.0, 5.0, 1, tr(" µm"),
                                   tr("How far inside the image's edges the walls stand"));
    form->addRow(tr("Chamber"), row(this, {chamber_walls_, chamber_margin_um_}));
}

void SourcePanel::buildCameraPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    camera_list_ = new QComboBox(this);
    camera_list_->setObjectName("cameraDevices");
    camera_list_->setToolTip(
        tr("The video capture devices this computer has (V4L2); choosing "
           "one sets the index"));
    auto* camera_refresh = new QPushButton(tr("Refresh"), this);
    camera_refresh->setObjectName("cameraRefresh");
    camera_refresh->setToolTip(tr("List the video capture devices again"));
    auto* list_row = new QWidget(this);
    auto* list_layout = new QHBoxLayout(list_row);
    list_layout->setContentsMargins(0, 0, 0, 0);
    list_layout->addWidget(camera_list_, 1);
    list_layout->addWidget(camera_refresh);
    form->addRow(tr("Device"), list_row);
    camera_index_ =
        intBox(this, "cameraIndex", 0, 63, tr("OpenCV camera index (0 = /dev/video0 on Linux)"));
    form->addRow(tr("Camera index"), camera_index_);
    connect(camera_refresh, &QPushButton::clicked, this, &SourcePanel::refreshVideoDevices);
    connect(camera_list_, &QComboBox::activated, this, [this](int row) {
        const QVariant index = camera_list_->itemData(row);
        if (index.isValid())
            camera_index_->setValue(index.toInt());
    });
    refreshVideoDevices();
}

void SourcePanel::refreshVideoDevices() {
    camera_list_->clear();
    const std::vector<camera::VideoDeviceInfo> devices = camera::listVideoDevices();
    if (devices.empty())
        camera_list_->addItem(tr("none found"));
    for (const camera::VideoDeviceInfo& d : devices) {
        camera_list_->addItem(
            QStringLiteral("%1: %2 (%3)")
                .arg(d.index)
                .arg(QString::fromStdString(d.name), QString::fromStdString(d.device_path)),
            d.index);
    }
}

void SourcePanel::buildGenicamPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    genicam_device_ = new QComboBox(this);
    genicam_device_->setObjectName("genicamDevice");
    genicam_device_->setEditable(true);
    genicam_device_->setInsertPolicy(QComboBox::NoInsert);
    genicam_device_->lineEdit()->setPlaceholderText(tr("empty = first camera"));
    genicam_device_->setToolTip(
        tr("Camera ID as Aravis lists it (vendor-model-serial, or a GigE address); "
           "'fake' is Aravis's simulated camera; empty opens the first camera found"));
    genicam_device_->addItem(QStringLiteral("fake"));
    genicam_device_->setItemData(0, tr("Aravis's simulated camera (no hardware)"), Qt::ToolTipRole);
    refresh_ = new QPushButton(tr("Refresh"), this);
    refresh_->setObjectName("sourceRefresh");
    refresh_->setToolTip(tr("List the USB3 Vision and GigE Vision cameras again"));
    auto* device_row = new QWidget(this);
    auto* device_layout = new QHBoxLayout(device_row);
    device_layout->setContentsMargins(0, 0, 0, 0);
    device_layout->addWidget(genicam_device_, 1);
    device_layout->addWidget(refresh_);
    form->addRow(tr("Camera"), device_row);

    set_exposure_ = new QCheckBox(tr("set"), this);
    set_exposure_->setObjectName("genicamSetExposure");
    set_exposure_->setToolTip(tr("Unchecked: keep the camera's own exposure"));
    exposure_us_ = doubleBox(this, "genicamExposure", 1.0, 1e7, 100.0, 0, tr(" µs"),
                             tr("ExposureTime requested at open; the camera may round it"));
    form->addRow(tr("Exposure"), row(this, {set_exposure_, exposure_us_}));
    set_gain_ = new QCheckBox(tr("set"), this);
    set_gain_->setObjectName("genicamSetGain");
    set_gain_->setToolTip(tr("Unchecked: keep the camera's own gain"));
    gain_dB_ = doubleBox(this, "genicamGain", -20.0, 60.0, 0.5, 1, tr(" dB"),
                         tr("Gain requested at open; the camera may round it"));
    form->addRow(tr("Gain"), row(this, {set_gain_, gain_dB_}));

    set_roi_ = new QCheckBox(tr("set region of interest"), this);
    set_roi_->setObjectName("genicamSetRoi");
    set_roi_->setToolTip(
        tr("Read out only part of the sensor (faster); offsets and sizes are rounded down to "
           "the camera's increments"));
    form->addRow(tr("ROI"), set_roi_);
    const QString px = tr(" px");
    roi_x_ = intBox(this, "genicamRoiX", 0, 65535, tr("ROI left edge"));
    roi_y_ = intBox(this, "genicamRoiY", 0, 65535, tr("ROI top edge"));
    roi_w_ = intBox(this, "genicamRoiWidth", 1, 65535, tr("ROI width"));
    roi_h_ = intBox(this, "genicamRoiHeight", 1, 65535, tr("ROI height"));
    for (QSpinBox* b : {roi_x_, roi_y_, roi_w_, roi_h_})
        b->setSuffix(px);
    roi_w_->setValue(640);
    roi_h_->setValue(480);
    form->addRow(tr("  offset x, y"), row(this, {roi_x_, roi_y_}));
    form->addRow(tr("  size w, h"), row(this, {roi_w_, roi_h_}));
}

void SourcePanel::buildVideoPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    video_path_ = new QLineEdit(this);
    video_path_->setObjectName("videoPath");
    video_path_->setPlaceholderText(tr("run.avi"));
    video_path_->setToolTip(tr("A video file FFmpeg can decode (AVI, MP4, MKV…)"));
    auto* browse = new QPushButton(tr("Browse…"), this);
    browse->setObjectName("videoBrowse");
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Video file"), video_path_->text(),
                                         tr("Videos (*.avi *.mp4 *.mkv *.mov);;All files (*)"));
        if (!path.isEmpty())
            video_path_->setText(path);
    });
    form->addRow(tr("File"), video_path_);
    form->addRow(QString(), browse);
}

void SourcePanel::buildImagesPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    image_pattern_ = new QLineEdit(this);
    image_pattern_->setObjectName("imagePattern");
    image_pattern_->setPlaceholderText(tr("frames/ or frames/img_%04d.png"));
    image_pattern_->setToolTip(
        tr("A folder of PNG/TIFF files (in name order) or a printf pattern; the frame rate "
           "below sets their timestamps"));
    auto* browse = new QPushButton(tr("Folder…"), this);
    browse->setObjectName("imagesBrowse");
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir =
            QFileDialog::getExistingDirectory(this, tr("Image folder"), image_pattern_->text());
        if (!dir.isEmpty())
            image_pattern_->setText(dir);
    });
    form->addRow(tr("Images"), image_pattern_);
    form->addRow(QString(), browse);
}

void SourcePanel::buildOtherPage(QStackedWidget* pages) {
    QFormLayout* form = pageForm(pages);
    other_spec_ = new QLineEdit(this);
    other_spec_->setObjectName("otherSpec");
    other_spec_->setPlaceholderText(tr("replay:run or opencv:<pipeline>"));
    other_spec_->setToolTip(sourceHint(SourceKind::Other));
    form->addRow(tr("Spec"), other_spec_);
}

SourceKind SourcePanel::kind() const {
    return static_cast<SourceKind>(kind_->currentIndex());
}

SourceChoice SourcePanel::choice() const {
    SourceChoice c;
    c.kind = kind();
    c.camera_index = camera_index_->value();
    c.genicam_id = genicam_device_->currentText().trimmed().toStdString();
    c.video_path = video_path_->text().trimmed().toStdString();
    c.image_pattern = image_pattern_->text().trimmed().toStdString();
    c.other_spec = other_spec_->text().trimmed().toStdString();
    return c;
}

pipeline::PipelineSettings SourcePanel::settingsFrom(pipeline::PipelineSettings s) const {
    const SourceChoice c = choice();
    s.source.spec = c.toSpec();
    // The world also stands behind simulated coils under a real camera: always taken.
    s.simulation.distractor_count = bead_count_->value();
    s.simulation.speed_um_s = speed_um_s_->value();
    s.simulation.offset_deg =
        random_offset_->isChecked() ? std::nullopt : std::optional<double>(offset_deg_->value());
    s.simulation.noise_scale = noise_scale_->value();
    s.simulation.chamber_walls = chamber_walls_->isChecked();
    s.simulation.chamber_margin_um = chamber_margin_um_->value();
    // The box holds 31 bits: a larger seed from a config file stays unless the user edits it.
    const auto shown_seed = static_cast<std::uint64_t>(seed_->value());
    if (shown_seed != std::min<std::uint64_t>(s.simulation.seed, INT_MAX))
        s.simulation.seed = shown_seed;
    const double fps = fps_->value();
    switch (c.kind) {
        case SourceKind::Simulated:
            s.simulation.um_per_px = um_per_px_->value();
            if (fps > 0.0)
                s.simulation.fps = fps;
            break;
        case SourceKind::ImageSequence:
            s.source.fps = fps;
            s.source.um_per_px = um_per_px_->value();
            break;
        case SourceKind::Genicam: {
            camera::GenicamSettings& g = s.source.genicam;
            g.frame_rate_fps = fps > 0.0 ? std::optional<double>(fps) : std::nullopt;
            g.exposure_us = set_exposure_->isChecked()
                                ? std::optional<double>(exposure_us_->value())
                                : std::nullopt;
            g.gain_dB =
                set_gain_->isChecked() ? std::optional<double>(gain_dB_->value()) : std::nullopt;
            g.roi = set_roi_->isChecked()
                        ? std::optional<camera::GenicamRoi>(camera::GenicamRoi{
                              roi_x_->value(), roi_y_->value(), roi_w_->value(), roi_h_->value()})
                        : std::nullopt;
            s.source.um_per_px = um_per_px_->value();
            break;
        }
        case SourceKind::Camera:
        case SourceKind::VideoFile:
        case SourceKind::Other:
            s.source.um_per_px = um_per_px_->value();
            break;
    }
    return s;
}

void SourcePanel::setSettings(const pipeline::PipelineSettings& s) {
    const SourceChoice c = SourceChoice::fromSpec(s.source.spec);
    // Only the field of the spec's kind: the names typed for the other kinds are kept.
    switch (c.kind) {
        case SourceKind::Simulated:
            break;
        case SourceKind::Camera:
            camera_index_->setValue(c.camera_index);
            break;
        case SourceKind::Genicam: {
            genicam_device_->setEditText(QString::fromStdString(c.genicam_id));
            const camera::GenicamSettings& g = s.source.genicam;
            set_exposure_->setChecked(g.exposure_us.has_value());
            if (g.exposure_us)
                exposure_us_->setValue(*g.exposure_us);
            set_gain_->setChecked(g.gain_dB.has_value());
            if (g.gain_dB)
                gain_dB_->setValue(*g.gain_dB);
            set_roi_->setChecked(g.roi.has_value());
            if (g.roi) {
                roi_x_->setValue(g.roi->x_px);
                roi_y_->setValue(g.roi->y_px);
                roi_w_->setValue(g.roi->width_px);
                roi_h_->setValue(g.roi->height_px);
            }
            break;
        }
        case SourceKind::VideoFile:
            video_path_->setText(QString::fromStdString(c.video_path));
            break;
        case SourceKind::ImageSequence:
            image_pattern_->setText(QString::fromStdString(c.image_pattern));
            break;
        case SourceKind::Other:
            other_spec_->setText(QString::fromStdString(c.other_spec));
            break;
    }
    bead_count_->setValue(s.simulation.distractor_count);
    speed_um_s_->setValue(s.simulation.speed_um_s);
    random_offset_->setChecked(!s.simulation.offset_deg.has_value());
    if (s.simulation.offset_deg)
        offset_deg_->setValue(*s.simulation.offset_deg);
    noise_scale_->setValue(s.simulation.noise_scale);
    chamber_walls_->setChecked(s.simulation.chamber_walls);
    chamber_margin_um_->setValue(s.simulation.chamber_margin_um);
    seed_->setValue(static_cast<int>(std::min<std::uint64_t>(s.simulation.seed, INT_MAX)));

    for (RateAndScale& r : rates_)
        r = {0.0, s.source.um_per_px};
    rates_[index(SourceKind::Simulated)] = {s.simulation.fps, s.simulation.um_per_px};
    rates_[index(SourceKind::ImageSequence)].fps = s.source.fps;
    rates_[index(SourceKind::Genicam)].fps = s.source.genicam.frame_rate_fps.value_or(0.0);

    const QSignalBlocker block(kind_);
    kind_->setCurrentIndex(index(c.kind));
    shown_kind_ = c.kind;
    pages_->setCurrentIndex(index(c.kind));
    fitPages();
    fps_->setValue(rates_[index(c.kind)].fps);
    um_per_px_->setValue(rates_[index(c.kind)].um_per_px);
    updateEnabled();
}

void SourcePanel::onKindChanged() {
    rates_[index(shown_kind_)] = {fps_->value(), um_per_px_->value()};
    shown_kind_ = kind();
    pages_->setCurrentIndex(index(shown_kind_));
    fitPages();
    fps_->setValue(rates_[index(shown_kind_)].fps);
    um_per_px_->setValue(rates_[index(shown_kind_)].um_per_px);
    updateEnabled();
}

void SourcePanel::fitPages() {
    // A stack is as tall as its tallest page unless the hidden ones say they need nothing.
    for (int i = 0; i < pages_->count(); ++i) {
        const QSizePolicy::Policy p =
            i == pages_->currentIndex() ? QSizePolicy::Preferred : QSizePolicy::Ignored;
        pages_->widget(i)->setSizePolicy(p, p);
    }
    pages_->updateGeometry();
}

void SourcePanel::updateEnabled() {
    const SourceKind k = kind();
    fps_->setEnabled(k == SourceKind::Simulated || k == SourceKind::ImageSequence ||
                     k == SourceKind::Genicam);
    offset_deg_->setEnabled(!random_offset_->isChecked());
    chamber_margin_um_->setEnabled(chamber_walls_->isChecked());
    exposure_us_->setEnabled(set_exposure_->isChecked());
    gain_dB_->setEnabled(set_gain_->isChecked());
    for (QSpinBox* b : {roi_x_, roi_y_, roi_w_, roi_h_})
        b->setEnabled(set_roi_->isChecked());
}

void SourcePanel::start() {
    // Aravis's device list is not safe to update while a camera opens: let a scan finish.
    if (scan_.joinable())
        scan_.join();
    const pipeline::PipelineSettings s = settingsFrom(loop_.settings());
    saveValues();
    // Returns at once: the port's worker opens the source; the window shows its progress and
    // its outcome (showStatus) from the port's state.
    loop_.restart(s);
}

void SourcePanel::stop() {
    loop_.requestStop();
}

void SourcePanel::setBusy(bool busy) {
    start_->setEnabled(!busy);
}

void SourcePanel::showSourceDescription(const std::string& description) {
    const QString text = QString::fromStdString(description);
    if (description_->text() != text)
        description_->setText(text);
}

void SourcePanel::showStatus(const QString& text) {
    status_->setText(text);
}

void SourcePanel::refreshDevices() {
    if (!refresh_->isEnabled())
        return;  // a scan is under way
    refresh_->setEnabled(false);
    refresh_->setText(tr("Scanning…"));
    if (scan_.joinable())
        scan_.join();  // the previous scan, already delivered
    scan_ = std::jthread([this] {
        std::vector<camera::GenicamDeviceInfo> devices =
            camera::listGenicamCameras(/*include_fake=*/true);
        QMetaObject::invokeMethod(
            this, [this, devices = std::move(devices)] { showGenicamDevices(devices); },
            Qt::QueuedConnection);
    });
}

void SourcePanel::showGenicamDevices(const std::vector<camera::GenicamDeviceInfo>& devices) {
    scanned_ = true;
    const QString typed = genicam_device_->currentText();
    genicam_device_->clear();
    genicam_device_->addItem(QStringLiteral("fake"));
    genicam_device_->setItemData(0, tr("Aravis's simulated camera (no hardware)"), Qt::ToolTipRole);
    int real = 0;
    for (const camera::GenicamDeviceInfo& d : devices) {
        // Aravis lists its simulated camera under another name; 'fake' is how to open it.
        if (d.protocol == "Fake")
            continue;
        genicam_device_->addItem(QString::fromStdString(d.id));
        genicam_device_->setItemData(
            genicam_device_->count() - 1,
            QString::fromStdString(d.vendor + " " + d.model + " · serial " + d.serial + " · " +
                                   d.protocol),
            Qt::ToolTipRole);
        ++real;
    }
    genicam_device_->setEditText(typed);
    refresh_->setText(tr("Refresh"));
    refresh_->setEnabled(true);
    status_->setText(real == 0 ? tr("No GenICam camera found (connected and powered? GigE "
                                    "cameras must be on this host's subnet); 'fake' works "
                                    "without one.")
                               : tr("%n GenICam camera(s) found.", nullptr, real));
    emit devicesRefreshed();
}

void SourcePanel::restoreValues() {
    const QSettings q;
    const QString g = kGroup;
    camera_index_->setValue(q.value(g + "cameraIndex", 0).toInt());
    genicam_device_->setEditText(q.value(g + "genicamId", QStringLiteral("fake")).toString());
    video_path_->setText(q.value(g + "videoPath").toString());
    image_pattern_->setText(q.value(g + "imagePattern").toString());
    other_spec_->setText(q.value(g + "otherSpec").toString());
    set_exposure_->setChecked(q.value(g + "setExposure", false).toBool());
    exposure_us_->setValue(q.value(g + "exposure_us", 10000.0).toDouble());
    set_gain_->setChecked(q.value(g + "setGain", false).toBool());
    gain_dB_->setValue(q.value(g + "gain_dB", 0.0).toDouble());
    set_roi_->setChecked(q.value(g + "setRoi", false).toBool());
    const QList<QVariant> roi = q.value(g + "roi").toList();
    if (roi.size() == 4) {
        roi_x_->setValue(roi[0].toInt());
        roi_y_->setValue(roi[1].toInt());
        roi_w_->setValue(roi[2].toInt());
        roi_h_->setValue(roi[3].toInt());
    }
}

void SourcePanel::saveValues() const {
    QSettings q;
    const QString g = kGroup;
    q.setValue(g + "cameraIndex", camera_index_->value());
    q.setValue(g + "genicamId", genicam_device_->currentText());
    q.setValue(g + "videoPath", video_path_->text());
    q.setValue(g + "imagePattern", image_pattern_->text());
    q.setValue(g + "otherSpec", other_spec_->text());
    q.setValue(g + "setExposure", set_exposure_->isChecked());
    q.setValue(g + "exposure_us", exposure_us_->value());
    q.setValue(g + "setGain", set_gain_->isChecked());
    q.setValue(g + "gain_dB", gain_dB_->value());
    q.setValue(g + "setRoi", set_roi_->isChecked());
    q.setValue(g + "roi",
               QList<QVariant>{roi_x_->value(), roi_y_->value(), roi_w_->value(), roi_h_->value()});
}

}  // namespace microsteer::ui
