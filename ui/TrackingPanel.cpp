#include "TrackingPanel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>

#include <cmath>

namespace microsteer::ui {
namespace {

// The detector's own defaults when the size range is unset: 0.4x and 2x the expected size.
constexpr double kDefaultMinFraction = 0.4;
constexpr double kDefaultMaxFraction = 2.0;
// The loop's search region when unset, and the range the settings accept, in diameters.
constexpr double kDefaultSearchDiameters = 4.0;
constexpr double kMinSearchDiameters = 2.0;
constexpr double kMaxSearchDiameters = 40.0;

QDoubleSpinBox* umBox(QWidget* parent, const char* name, const QString& tip) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setRange(0.1, 200.0);
    box->setSingleStep(0.1);
    box->setDecimals(1);
    box->setSuffix(QStringLiteral(" µm"));
    box->setToolTip(tip);
    box->setKeyboardTracking(false);
    return box;
}

}  // namespace

TrackingPanel::TrackingPanel(LoopPort& loop, QWidget* parent)
    : QWidget(parent), loop_(loop), base_(loop.settings().tracking) {
    auto* form = new QFormLayout(this);

    polarity_ = new QComboBox(this);
    polarity_->setObjectName("polarity");
    polarity_->addItem(tr("Dark (bright field)"), static_cast<int>(vision::Polarity::Dark));
    polarity_->addItem(tr("Bright (fluorescence)"), static_cast<int>(vision::Polarity::Bright));
    polarity_->addItem(tr("Auto"), static_cast<int>(vision::Polarity::Auto));
    polarity_->setToolTip(
        tr("Whether robots are darker or brighter than the background; Auto "
           "decides per frame"));
    form->addRow(tr("Polarity"), polarity_);

    auto_threshold_ = new QCheckBox(tr("Automatic threshold"), this);
    auto_threshold_->setObjectName("autoThreshold");
    auto_threshold_->setToolTip(
        tr("Threshold from the image noise (a multiple of its robust spread)"));
    form->addRow(QString(), auto_threshold_);

    threshold_ = new QDoubleSpinBox(this);
    threshold_->setObjectName("threshold");
    threshold_->setRange(0.5, 255.0);
    threshold_->setDecimals(1);
    threshold_->setKeyboardTracking(false);
    threshold_->setToolTip(
        tr("Manual threshold on the background-flattened image, in grey "
           "levels towards the robot's polarity"));
    form->addRow(tr("Threshold"), threshold_);

    min_diameter_um_ = umBox(this, "minDiameter", tr("Smaller blobs are not robots"));
    form->addRow(tr("Min diameter"), min_diameter_um_);
    max_diameter_um_ = umBox(this, "maxDiameter", tr("Larger blobs are not robots"));
    form->addRow(tr("Max diameter"), max_diameter_um_);
    search_region_um_ = umBox(this, "searchRegion",
                              tr("Side of the square the selected robot is looked for in, round "
                                 "where it should be (drawn faintly on the view). Larger follows "
                                 "faster or jerkier motion; smaller is cheaper and less easily "
                                 "confused by neighbours"));
    form->addRow(tr("Search region"), search_region_um_);

    setSettings(base_);

    connect(polarity_, &QComboBox::currentIndexChanged, this, &TrackingPanel::apply);
    connect(auto_threshold_, &QCheckBox::toggled, this, &TrackingPanel::apply);
    for (QDoubleSpinBox* d : {threshold_, min_diameter_um_, max_diameter_um_, search_region_um_})
        connect(d, &QDoubleSpinBox::valueChanged, this, &TrackingPanel::apply);
}

void TrackingPanel::setSettings(const pipeline::TrackingSettings& tracking) {
    updating_ = true;
    base_ = tracking;
    const vision::DetectorSettings& s = tracking.detector;
    polarity_->setCurrentIndex(polarity_->findData(static_cast<int>(s.polarity)));
    auto_threshold_->setChecked(!s.threshold.has_value());
    threshold_->setValue(s.threshold.value_or(10.0));
    threshold_->setEnabled(s.threshold.has_value());
    min_diameter_um_->setValue(s.min_diameter_um.value_or(kDefaultMinFraction * s.diameter_um));
    max_diameter_um_->setValue(s.max_diameter_um.value_or(kDefaultMaxFraction * s.diameter_um));
    search_region_um_->setRange(kMinSearchDiameters * s.diameter_um,
                                kMaxSearchDiameters * s.diameter_um);
    search_region_um_->setValue(
        tracking.roi_size_um.value_or(kDefaultSearchDiameters * s.diameter_um));
    updating_ = false;
}

pipeline::TrackingSettings TrackingPanel::settings() const {
    pipeline::TrackingSettings tracking = base_;
    vision::DetectorSettings& s = tracking.detector;
    s.polarity = static_cast<vision::Polarity>(polarity_->currentData().toInt());
    s.threshold =
        auto_threshold_->isChecked() ? std::nullopt : std::optional<double>(threshold_->value());
    s.min_diameter_um = min_diameter_um_->value();
    s.max_diameter_um = max_diameter_um_->value();
    // Left at the default, the region stays unset and keeps following the robot's diameter.
    const double region_um = search_region_um_->value();
    const double default_um = kDefaultSearchDiameters * s.diameter_um;
    const bool is_default = std::abs(region_um - default_um) < 0.05;
    tracking.roi_size_um =
        is_default && !base_.roi_size_um ? std::nullopt : std::optional<double>(region_um);
    return tracking;
}

void TrackingPanel::apply() {
    threshold_->setEnabled(!auto_threshold_->isChecked());
    if (updating_)
        return;
    base_ = settings();
    loop_.applyTrackingSettings(base_);
}

}  // namespace microsteer::ui
