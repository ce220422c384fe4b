#include "FieldModeBox.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QStackedWidget>
#include <QVBoxLayout>

#include <cmath>

#include "CompassWidget.h"

namespace microsteer::ui {

namespace {

using pipeline::FieldMode;

// The stacked pages, one per kind of parameters.
enum Page { kClosedLoopPage = 0, kManualPage, kRollingPage, kScriptPage };

Page pageFor(FieldMode mode) {
    switch (mode) {
        case FieldMode::ClosedLoop:
            return kClosedLoopPage;
        case FieldMode::Manual:
            return kManualPage;
        case FieldMode::Rolling:
        case FieldMode::ClosedLoopRolling:
            return kRollingPage;
        case FieldMode::Scripted:
            return kScriptPage;
    }
    return kClosedLoopPage;
}

QDoubleSpinBox* numberBox(QWidget* parent, const char* name, double min, double max, double step,
                          int decimals, const QString& suffix, const QString& tip) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setRange(min, max);
    box->setSingleStep(step);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    box->setToolTip(tip);
    box->setKeyboardTracking(false);
    return box;
}

QWidget* formPage(QStackedWidget* pages, QFormLayout*& form) {
    auto* page = new QWidget(pages);
    form = new QFormLayout(page);
    form->setContentsMargins(0, 0, 0, 0);
    pages->addWidget(page);
    return page;
}

}  // namespace

FieldModeBox::FieldModeBox(LoopPort& loop, QWidget* parent)
    : QWidget(parent), loop_(loop), base_(loop.settings().field) {
    setToolTip(tr("What the coils do once armed, and each mode's parameters"));
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto* top = new QFormLayout;
    layout->addLayout(top);
    buildModeRow(top);

    pages_ = new QStackedWidget(this);
    layout->addWidget(pages_);
    // The pages are added in Page order, so the enum indexes the stack.
    buildClosedLoopPage();
    buildManualPage();
    buildRollingPage();
    buildScriptPage();

    setSettings(base_);
    connectEdits();
}

void FieldModeBox::buildModeRow(QFormLayout* top) {
    mode_ = new QComboBox(this);
    mode_->setObjectName("fieldMode");
    mode_->addItem(tr("Closed loop (orient)"), static_cast<int>(FieldMode::ClosedLoop));
    mode_->addItem(tr("Manual field"), static_cast<int>(FieldMode::Manual));
    mode_->addItem(tr("Rolling (open loop)"), static_cast<int>(FieldMode::Rolling));
    mode_->addItem(tr("Closed-loop rolling"), static_cast<int>(FieldMode::ClosedLoopRolling));
    mode_->addItem(tr("Scripted"), static_cast<int>(FieldMode::Scripted));
    mode_->setToolTip(
        tr("What the coils do once armed. Every mode keeps the coil limits, "
           "and Space (STOP) zeroes the field in every mode."));
    top->addRow(tr("Field mode"), mode_);
}

void FieldModeBox::buildClosedLoopPage() {
    QFormLayout* form = nullptr;
    formPage(pages_, form);
    auto* closed = new QLabel(tr("The controller steers the selected robot to the target or "
                                 "along the path."),
                              pages_->widget(kClosedLoopPage));
    closed->setWordWrap(true);
    form->addRow(closed);
}

void FieldModeBox::buildManualPage() {
    QFormLayout* form = nullptr;
    formPage(pages_, form);
    compass_ = new CompassWidget(pages_->widget(kManualPage));
    compass_->setObjectName("fieldCompass");
    form->addRow(compass_);
    manual_mT_ = numberBox(this, "manualField", 0.0, 50.0, 0.1, 2, tr(" mT"),
                           tr("In-plane field; the coil limits scale a larger request down"));
    form->addRow(tr("Field"), manual_mT_);
    manual_z_mT_ = numberBox(this, "manualFieldZ", -50.0, 50.0, 0.1, 2, tr(" mT"),
                             tr("Vertical field (towards the objective)"));
    form->addRow(tr("Bz"), manual_z_mT_);
}

void FieldModeBox::buildRollingPage() {
    QFormLayout* form = nullptr;
    formPage(pages_, form);
    amplitude_mT_ = numberBox(this, "rollingAmplitude", 0.0, 50.0, 0.1, 2, tr(" mT"),
                              tr("Amplitude of the rotating field"));
    form->addRow(tr("Amplitude"), amplitude_mT_);
    frequency_Hz_ = numberBox(this, "rollingFrequency", 0.0, 100.0, 0.1, 2, tr(" Hz"),
                              tr("Revolutions per second; below half the frame rate"));
    form->addRow(tr("Frequency"), frequency_Hz_);
    alpha_deg_ = numberBox(this, "rollingAlpha", -360.0, 360.0, 5.0, 1, tr("°"),
                           tr("Heading of the rotation axis; the bead rolls at alpha - 90°"));
    alpha_deg_->setWrapping(true);
    form->addRow(tr("Alpha (axis)"), alpha_deg_);
    gamma_deg_ = numberBox(this, "rollingGamma", 0.0, 180.0, 5.0, 1, tr("°"),
                           tr("Axis from the vertical: 90° rolls, 0° spins in place"));
    form->addRow(tr("Gamma (tilt)"), gamma_deg_);
    psi_deg_ = numberBox(this, "rollingPsi", 0.0, 90.0, 5.0, 1, tr("°"),
                         tr("Cone half-angle about the axis: 90° is a plain rotation"));
    form->addRow(tr("Psi (cone)"), psi_deg_);
    rolling_note_ = new QLabel(pages_->widget(kRollingPage));
    rolling_note_->setWordWrap(true);
    form->addRow(rolling_note_);
}

void FieldModeBox::buildScriptPage() {
    QFormLayout* form = nullptr;
    formPage(pages_, form);
    auto* open = new QPushButton(tr("Open script…"), pages_->widget(kScriptPage));
    open->setObjectName("openScript");
    open->setToolTip(tr("A CSV or JSON file of timed field actions (docs/control.md)"));
    open->setFocusPolicy(Qt::NoFocus);
    form->addRow(open);
    script_label_ = new QLabel(tr("No script"), pages_->widget(kScriptPage));
    script_label_->setObjectName("scriptStatus");
    script_label_->setToolTip(tr("The script that plays once armed, or why a file was refused"));
    script_label_->setWordWrap(true);
    form->addRow(script_label_);
    connect(open, &QPushButton::clicked, this, &FieldModeBox::chooseScript);
}

void FieldModeBox::connectEdits() {
    connect(mode_, &QComboBox::currentIndexChanged, this, &FieldModeBox::apply);
    connect(compass_, &CompassWidget::directionChanged, this, &FieldModeBox::apply);
    for (QDoubleSpinBox* d :
         {manual_mT_, manual_z_mT_, amplitude_mT_, frequency_Hz_, alpha_deg_, gamma_deg_, psi_deg_})
        connect(d, &QDoubleSpinBox::valueChanged, this, &FieldModeBox::apply);
}

void FieldModeBox::setSettings(const pipeline::FieldModeSettings& s) {
    updating_ = true;
    base_ = s;
    mode_->setCurrentIndex(mode_->findData(static_cast<int>(s.mode)));
    compass_->setDirection(s.manual_direction_deg);
    manual_mT_->setValue(s.manual_magnitude_mT);
    manual_z_mT_->setValue(s.manual_z_mT);
    amplitude_mT_->setValue(s.rolling_amplitude_mT);
    frequency_Hz_->setValue(s.rolling_frequency_Hz);
    alpha_deg_->setValue(s.rolling_alpha_deg);
    gamma_deg_->setValue(s.rolling_gamma_deg);
    psi_deg_->setValue(s.rolling_psi_deg);
    updating_ = false;
    updatePages();
}

pipeline::FieldModeSettings FieldModeBox::settings() const {
    pipeline::FieldModeSettings s = base_;
    s.mode = static_cast<FieldMode>(mode_->currentData().toInt());
    s.manual_direction_deg = compass_->direction_deg();
    s.manual_magnitude_mT = manual_mT_->value();
    s.manual_z_mT = manual_z_mT_->value();
    s.rolling_amplitude_mT = amplitude_mT_->value();
    s.rolling_frequency_Hz = frequency_Hz_->value();
    s.rolling_alpha_deg = alpha_deg_->value();
    s.rolling_gamma_deg = gamma_deg_->value();
    s.rolling_psi_deg = psi_deg_->value();
    return s;
}

bool FieldModeBox::manualMode() const {
    return static_cast<FieldMode>(mode_->currentData().toInt()) == FieldMode::Manual;
}

bool FieldModeBox::pointManualField(double direction_deg) {
    if (!manualMode() || !std::isfinite(direction_deg))
        return false;
    compass_->setDirection(direction_deg);
    apply();
    return true;
}

void FieldModeBox::updatePages() {
    const auto mode = static_cast<FieldMode>(mode_->currentData().toInt());
    pages_->setCurrentIndex(pageFor(mode));
    const bool closed_loop_rolling = mode == FieldMode::ClosedLoopRolling;
    alpha_deg_->setEnabled(!closed_loop_rolling);
    rolling_note_->setText(closed_loop_rolling
                               ? tr("The controller chooses alpha to roll the selected robot "
                                    "to the goal, correcting its heading error as it learns it.")
                               : tr("Open loop: the field turns about the axis at alpha; a "
                                    "bead on the glass rolls towards alpha - 90°."));
}

void FieldModeBox::apply() {
    updatePages();
    if (updating_)
        return;
    base_ = settings();
    loop_.applyFieldMode(base_, base_.mode == FieldMode::Scripted ? script_ : nullptr);
}

bool FieldModeBox::loadScript(const QString& path) {
    Result<pipeline::FieldScript> script = pipeline::readFieldScript(path.toStdString());
    if (!script) {
        script_label_->setText(
            tr("Not loaded: %1").arg(QString::fromStdString(script.error().message)));
        return false;
    }
    script_label_->setText(tr("%1: %2 actions, %3 s")
                               .arg(QFileInfo(path).fileName())
                               .arg(script.value().actions.size())
                               .arg(script.value().duration_s(), 0, 'f', 1));
    script_ = std::make_shared<const pipeline::FieldScript>(std::move(script.value()));
    base_.script_file = path.toStdString();
    updating_ = true;
    mode_->setCurrentIndex(mode_->findData(static_cast<int>(FieldMode::Scripted)));
    updating_ = false;
    apply();
    return true;
}

void FieldModeBox::chooseScript() {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Open a field script"), QString(),
                                     tr("Field scripts (*.csv *.json);;All files (*)"));
    if (!path.isEmpty())
        loadScript(path);
}

}  // namespace microsteer::ui
