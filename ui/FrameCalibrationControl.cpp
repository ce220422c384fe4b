#include "FrameCalibrationControl.h"

#include <QAction>
#include <QMessageBox>
#include <QPushButton>

#include <cmath>

namespace microsteer::ui {

namespace {

// The status bar line while it runs.
constexpr int kRunningLine_ms = 8000;

QString describeFit(const coils::CameraFrameFit& fit) {
    return QObject::tr(
               "<p><b>Rotation %1° ± %2°, %3.</b></p>"
               "<p>Residual %4° RMS over %5 headings; the other handedness fits to %6° RMS. "
               "%7</p>"
               "<p>The rotation includes the robot's own angle between its moment and its "
               "motion (the two cannot be told apart from motion); the controller's offset "
               "estimate corrects what remains.</p>"
               "<p>Apply sets coils.camera_rotation_deg and coils.camera_mirror for this "
               "session; Session &gt; Export settings saves them.</p>")
        .arg(fit.frame.rotation_deg(), 0, 'f', 1)
        .arg(fit.rotation_sigma_deg, 0, 'f', 1)
        .arg(fit.frame.mirrored() ? QObject::tr("mirrored") : QObject::tr("not mirrored"))
        .arg(fit.residual_rms_deg, 0, 'f', 1)
        .arg(fit.samples)
        .arg(fit.other_residual_rms_deg, 0, 'f', 0)
        .arg(fit.confident ? QObject::tr("A confident fit.")
                           : QString::fromStdString(fit.verdict).toHtmlEscaped());
}

}  // namespace

FrameCalibrationControl::FrameCalibrationControl(LoopPort& loop, QWidget* parent)
    : QObject(parent), loop_(loop), parent_(parent) {
    action_ = new QAction(tr("Calibrate camera-to-coil &frame"), this);
    action_->setObjectName("calibrateFrameAction");
    action_->setToolTip(
        tr("Arms the coils and points the field in 8 directions in turn (about 30 s); fits the "
           "image's rotation and mirror against the coils from the selected robot's motion"));
    connect(action_, &QAction::triggered, this, &FrameCalibrationControl::start);
}

QMessageBox* FrameCalibrationControl::resultDialog() const {
    return dialog_.data();
}

void FrameCalibrationControl::start() {
    const pipeline::LoopSnapshot* s = last_;
    if (!s || s->telemetry.track_state == RobotTrackState::NoSelection) {
        emit status(tr("Calibrate camera-to-coil frame: left-click the robot first"), 6000);
        return;
    }
    if (running_ || requested_) {
        emit status(tr("The camera-to-coil frame calibration is already under way"), 4000);
        return;
    }
    pipeline::FrameCalibrationSettings settings;
    settings.field_magnitude_mT = loop_.settings().control.field_magnitude_mT;
    loop_.calibrateFrame(settings);
    requested_ = true;
    headings_done_ = -1;
    emit status(tr("Calibrating the camera-to-coil frame: the field turns in 8 steps"),
                kRunningLine_ms);
}

void FrameCalibrationControl::watch(const pipeline::LoopSnapshot* snapshot) {
    last_ = snapshot;
    if (!snapshot || !snapshot->frame_calibration)
        return;
    const pipeline::FrameCalibrationStatus& c = *snapshot->frame_calibration;
    if (c.running) {
        requested_ = false;
        running_ = true;
        const int done = static_cast<int>(c.samples.size());
        if (done != headings_done_) {
            headings_done_ = done;
            emit status(tr("Calibrating the camera-to-coil frame: heading %1 of %2")
                            .arg(c.heading_index + 1)
                            .arg(c.headings),
                        kRunningLine_ms);
        }
        return;
    }
    if (running_) {
        running_ = false;
        showResult(c);
    }
}

void FrameCalibrationControl::showResult(const pipeline::FrameCalibrationStatus& result) {
    if (dialog_)
        dialog_->close();
    auto* box = new QMessageBox(parent_);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->setObjectName("frameCalibrationResult");
    box->setWindowTitle(tr("Camera-to-coil frame"));
    box->setTextFormat(Qt::RichText);
    box->setModal(false);
    if (!result.fit) {
        box->setIcon(QMessageBox::Warning);
        box->setText(tr("<p><b>calibrate-frame failed.</b></p><p>%1</p>")
                         .arg(QString::fromStdString(result.failure).toHtmlEscaped()));
        box->addButton(QMessageBox::Close);
        emit status(tr("Camera-to-coil frame: calibration failed"), 8000);
    } else {
        const coils::CameraFrameFit fit = *result.fit;
        box->setIcon(fit.confident ? QMessageBox::Information : QMessageBox::Warning);
        box->setText(describeFit(fit));
        QPushButton* apply = box->addButton(tr("Apply"), QMessageBox::AcceptRole);
        apply->setObjectName("applyFrame");
        apply->setEnabled(fit.confident);
        box->addButton(QMessageBox::Close);
        connect(apply, &QPushButton::clicked, this, [this, fit] {
            loop_.applyCameraToCoilFrame(fit.frame.rotation_deg(), fit.frame.mirrored());
            emit status(tr("Camera-to-coil frame applied: rotation %1°, %2")
                            .arg(fit.frame.rotation_deg(), 0, 'f', 1)
                            .arg(fit.frame.mirrored() ? tr("mirrored") : tr("not mirrored")),
                        8000);
        });
        emit status(tr("Camera-to-coil frame found: rotation %1°, %2")
                        .arg(fit.frame.rotation_deg(), 0, 'f', 1)
                        .arg(fit.frame.mirrored() ? tr("mirrored") : tr("not mirrored")),
                    8000);
    }
    dialog_ = box;
    box->show();
}

}  // namespace microsteer::ui
