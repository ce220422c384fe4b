#include "ControlPanel.h"

#include "FieldModeBox.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

namespace microsteer::ui {
namespace {

QDoubleSpinBox* doubleBox(QWidget* parent, const char* name, double min, double max, double step,
                          int decimals, const QString& suffix, const QString& tip) {
    auto* box = new QDoubleSpinBox(parent);
    box->setObjectName(name);
    box->setRange(min, max);
    box->setSingleStep(step);
    box->setDecimals(decimals);
    box->setSuffix(suffix);
    box->setToolTip(tip);
    box->setKeyboardTracking(false);  // one change per finished edit, not per keystroke
    return box;
}

}  // namespace

ControlPanel::ControlPanel(LoopPort& loop, QWidget* parent)
    : QWidget(parent), loop_(loop), base_(loop.settings().control) {
    // Widgets are made in the order Tab visits them.
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    layout->addLayout(form);
    addControllerRows(form);
    addPathRows(form);

    field_modes_ = new FieldModeBox(loop, this);
    field_modes_->setObjectName("fieldModes");
    layout->addWidget(field_modes_);

    addArmRow(layout);
    layout->addStretch(1);

    setSettings(base_);
    connectEdits();
}

// Which controller, and its velocity estimate.
void ControlPanel::addControllerRows(QFormLayout* form) {
    mode_ = new QComboBox(this);
    mode_->setObjectName("controlMode");
    mode_->addItem(tr("Adaptive"), static_cast<int>(control::ControllerMode::Adaptive));
    mode_->addItem(tr("Paper (Algorithm 1)"), static_cast<int>(control::ControllerMode::Paper));
    mode_->addItem(tr("Paper, as the authors coded it"),
                   static_cast<int>(control::ControllerMode::PaperAsCoded));
    mode_->setToolTip(
        tr("Paper: Algorithm 1 as published (fixed N, field held for N positions).\n"
           "Paper, as coded: the authors' own code (field re-aimed at the goal every frame, "
           "rotation updated every 20 frames).\n"
           "Adaptive: N from the heading SNR, offset estimated every frame, latency "
           "compensated."));
    form->addRow(tr("Mode"), mode_);

    paper_n_ = new QSpinBox(this);
    paper_n_->setObjectName("paperN");
    paper_n_->setRange(2, 200);
    paper_n_->setKeyboardTracking(false);
    paper_n_->setToolTip(
        tr("Paper mode: positions per Algorithm 1 iteration (10 = 0.33 s at "
           "30 fps)"));
    form->addRow(tr("Paper N"), paper_n_);

    velocity_window_s_ =
        doubleBox(this, "velocityWindow", 0.03, 5.0, 0.05, 2, tr(" s"),
                  tr("Adaptive mode with a fixed N: velocity measured over this time"));
    form->addRow(tr("Velocity window"), velocity_window_s_);

    adaptive_n_ = new QCheckBox(tr("Adaptive N"), this);
    adaptive_n_->setObjectName("adaptiveN");
    adaptive_n_->setToolTip(
        tr("Adaptive mode: choose the smallest N whose heading SNR is good enough"));
    form->addRow(QString(), adaptive_n_);
}

// Targets and paths: arrival, nodes, following, field, end of path, planner.
void ControlPanel::addPathRows(QFormLayout* form) {
    arrival_um_ = doubleBox(this, "arrivalThreshold", 0.5, 100.0, 0.5, 1, tr(" µm"),
                            tr("A target or path node counts as reached closer than this"));
    form->addRow(tr("Arrival threshold"), arrival_um_);

    node_spacing_um_ = doubleBox(this, "nodeSpacing", 1.0, 200.0, 1.0, 1, tr(" µm"),
                                 tr("Drawn paths are resampled to nodes this far apart"));
    form->addRow(tr("Node spacing"), node_spacing_um_);

    following_ = new QComboBox(this);
    following_->setObjectName("pathFollowing");
    following_->addItem(tr("Pure pursuit"), static_cast<int>(control::PathFollowing::PurePursuit));
    following_->addItem(tr("Node by node"), static_cast<int>(control::PathFollowing::NodeByNode));
    following_->setToolTip(
        tr("Node by node: aim at each node until it is reached (Algorithm 2).\n"
           "Pure pursuit: aim at the point one look-ahead ahead along the path."));
    form->addRow(tr("Path following"), following_);

    lookahead_um_ = doubleBox(this, "lookahead", 0.5, 100.0, 0.5, 1, tr(" µm"),
                              tr("Pure pursuit: how far ahead along the path to aim"));
    form->addRow(tr("Look-ahead"), lookahead_um_);

    field_mT_ = doubleBox(this, "fieldMagnitude", 0.0, 10.0, 0.1, 2, tr(" mT"),
                          tr("In-plane field magnitude; the controller chooses its direction"));
    form->addRow(tr("Field"), field_mT_);

    end_of_path_ = new QComboBox(this);
    end_of_path_->setObjectName("endOfPath");
    end_of_path_->addItem(tr("Hold (orbit the last node)"),
                          static_cast<int>(control::EndOfPath::Hold));
    end_of_path_->addItem(tr("Stop (field off)"), static_cast<int>(control::EndOfPath::Stop));
    end_of_path_->setToolTip(tr("What to do after the last node of a path"));
    form->addRow(tr("End of path"), end_of_path_);

    planner_ = new QCheckBox(tr("Plan around obstacles"), this);
    planner_->setObjectName("planner");
    planner_->setToolTip(tr("Targets only: plan a path around the other particles"));
    form->addRow(QString(), planner_);
}

// Arm and Disarm, what arming still needs, and the gamepad's state.
void ControlPanel::addArmRow(QVBoxLayout* layout) {
    auto* buttons = new QHBoxLayout;
    auto* arm = new QPushButton(tr("Arm"), this);
    arm->setObjectName("armButton");
    arm->setToolTip(tr("Let the controller drive the field (Ctrl+A)"));
    arm->setFocusPolicy(Qt::NoFocus);
    auto* disarm = new QPushButton(tr("Disarm"), this);
    disarm->setObjectName("disarmButton");
    disarm->setToolTip(tr("Field off; the robot stays tracked (Ctrl+D)"));
    disarm->setFocusPolicy(Qt::NoFocus);
    buttons->addWidget(arm);
    buttons->addWidget(disarm);
    layout->addLayout(buttons);
    readiness_ = new QLabel(this);
    readiness_->setObjectName("armReadiness");
    readiness_->setWordWrap(true);
    readiness_->setToolTip(tr("What Arm needs that is still missing, or that the field is on"));
    layout->addWidget(readiness_);
    gamepad_ = new QLabel(this);
    gamepad_->setObjectName("gamepadStatus");
    gamepad_->setWordWrap(true);
    gamepad_->setToolTip(tr("The gamepad the window uses, and what its stick does now"));
    gamepad_->hide();
    layout->addWidget(gamepad_);
    connect(arm, &QPushButton::clicked, this, &ControlPanel::armRequested);
    connect(disarm, &QPushButton::clicked, this, &ControlPanel::disarmRequested);
}

// Every edit applies at once.
void ControlPanel::connectEdits() {
    for (QComboBox* c : {mode_, following_, end_of_path_})
        connect(c, &QComboBox::currentIndexChanged, this, &ControlPanel::apply);
    for (QDoubleSpinBox* d :
         {velocity_window_s_, arrival_um_, node_spacing_um_, lookahead_um_, field_mT_})
        connect(d, &QDoubleSpinBox::valueChanged, this, &ControlPanel::apply);
    connect(paper_n_, &QSpinBox::valueChanged, this, &ControlPanel::apply);
    for (QCheckBox* c : {adaptive_n_, planner_})
        connect(c, &QCheckBox::toggled, this, &ControlPanel::apply);
}

void ControlPanel::setSettings(const control::ControllerSettings& s) {
    updating_ = true;
    base_ = s;
    mode_->setCurrentIndex(mode_->findData(static_cast<int>(s.mode)));
    paper_n_->setValue(s.paper_window_n);
    velocity_window_s_->setValue(s.velocity_window_s);
    adaptive_n_->setChecked(s.adaptive_n);
    arrival_um_->setValue(s.arrival_threshold_um);
    node_spacing_um_->setValue(s.node_spacing_um);
    following_->setCurrentIndex(following_->findData(static_cast<int>(s.path_following)));
    lookahead_um_->setValue(s.lookahead_um);
    field_mT_->setValue(s.field_magnitude_mT);
    end_of_path_->setCurrentIndex(end_of_path_->findData(static_cast<int>(s.end_of_path)));
    planner_->setChecked(s.planner_enabled);
    updating_ = false;
    updateEnabled();
}

control::ControllerSettings ControlPanel::settings() const {
    control::ControllerSettings s = base_;
    s.mode = static_cast<control::ControllerMode>(mode_->currentData().toInt());
    s.paper_window_n = paper_n_->value();
    s.velocity_window_s = velocity_window_s_->value();
    s.adaptive_n = adaptive_n_->isChecked();
    s.arrival_threshold_um = arrival_um_->value();
    s.node_spacing_um = node_spacing_um_->value();
    s.path_following = static_cast<control::PathFollowing>(following_->currentData().toInt());
    s.lookahead_um = lookahead_um_->value();
    s.field_magnitude_mT = field_mT_->value();
    s.end_of_path = static_cast<control::EndOfPath>(end_of_path_->currentData().toInt());
    s.planner_enabled = planner_->isChecked();
    return s;
}

void ControlPanel::showReadiness(const QString& text) {
    if (readiness_->text() != text)
        readiness_->setText(text);
}

void ControlPanel::showGamepad(const QString& text, const QString& tooltip) {
    if (gamepad_->text() != text)
        gamepad_->setText(text);
    gamepad_->setToolTip(tooltip);
    gamepad_->show();
}

void ControlPanel::apply() {
    updateEnabled();
    if (updating_)
        return;
    base_ = settings();
    loop_.applyControllerSettings(base_);
}

void ControlPanel::updateEnabled() {
    const int mode = mode_->currentData().toInt();
    const bool paper = mode == static_cast<int>(control::ControllerMode::Paper);
    const bool adaptive = mode == static_cast<int>(control::ControllerMode::Adaptive);
    paper_n_->setEnabled(paper);
    adaptive_n_->setEnabled(adaptive);
    velocity_window_s_->setEnabled(adaptive && !adaptive_n_->isChecked());
    lookahead_um_->setEnabled(following_->currentData().toInt() ==
                              static_cast<int>(control::PathFollowing::PurePursuit));
}

}  // namespace microsteer::ui
