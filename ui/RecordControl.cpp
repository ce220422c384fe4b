#include "RecordControl.h"

#include <QAction>
#include <QCheckBox>
#include <QDir>
#include <QLabel>
#include <QLocale>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>

#include "RecordingTap.h"
#include "microsteer/pipeline/SnapshotRecorder.h"

namespace microsteer::ui {
namespace {

// Often enough for a seconds counter, rarely enough that status() costs nothing.
constexpr int kStatusPeriod_ms = 250;
constexpr auto kRawKey = "recording/raw_video";

}  // namespace

RecordControl::RecordControl(LoopPort& loop, QWidget* parent)
    : QObject(parent)
    , loop_(loop)
    , folder_(QDir(QStandardPaths::writableLocation(QStandardPaths::MoviesLocation))
                  .filePath(QStringLiteral("microsteer"))) {
    action_ = new QAction(tr("● &Record"), parent);
    action_->setObjectName("recordAction");
    action_->setCheckable(true);
    action_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
    action_->setToolTip(
        tr("Record the annotated video, the raw video (when \"raw video\" is on), "
           "the telemetry and tracks CSVs and the settings (Ctrl+R)"));
    action_->setEnabled(loop_.recordingTap() != nullptr);
    raw_toggle_ = new QCheckBox(tr("raw video"), parent);
    raw_toggle_->setObjectName("recordRawToggle");
    raw_toggle_->setToolTip(
        tr("Also record the raw video: the camera's frames as they came (grey stays grey), "
           "which replay: and offline re-tracking read"));
    raw_toggle_->setChecked(QSettings().value(kRawKey, true).toBool());
    raw_toggle_->setFocusPolicy(Qt::NoFocus);
    connect(raw_toggle_, &QCheckBox::toggled, this,
            [](bool on) { QSettings().setValue(kRawKey, on); });
    connect(action_, &QAction::triggered, this, [this](bool on) {
        if (on) {
            start();
        } else {
            stop();
        }
    });
    label_ = new QLabel(parent);
    label_->setObjectName("recordLabel");
    label_->setToolTip(tr("Elapsed time and size on disk of the current recording"));
    timer_ = new QTimer(this);
    connect(timer_, &QTimer::timeout, this, &RecordControl::poll);
}

RecordControl::~RecordControl() {
    stop();
}

bool RecordControl::start() {
    RecordingTap* tap = loop_.recordingTap();
    if (recorder_ || tap == nullptr) {
        action_->setChecked(isRecording());
        return isRecording();
    }
    const pipeline::PipelineSettings settings = loop_.settings();
    record::RecordingSettings recording;
    recording.folder = folder_.toStdString();
    recording.raw_video = raw_toggle_->isChecked();
    const auto snapshot = loop_.latestSnapshot();
    if (snapshot)
        recording.source_description = snapshot->source_description;
    // The nominal rate (only the last frame's duration and the container's nominal rate use
    // it; every frame carries its capture time): the settings', else the one measured.
    if (settings.source.spec == "sim" || settings.source.spec.empty()) {
        recording.container_fps = settings.simulation.fps;
    } else if (settings.source.fps > 0.0) {
        recording.container_fps = settings.source.fps;
    } else if (snapshot && snapshot->statistics.fps > 0.0) {
        recording.container_fps = snapshot->statistics.fps;
    }
    // The events CSV holds what happens from this press on.
    const std::shared_ptr<DeviceEventLog> events = loop_.eventLog();
    auto started = pipeline::SnapshotRecorder::start(recording, settings, events,
                                                     events ? events->lastSequence() : 0);
    if (!started) {
        finish(QString::fromStdString(started.error().message));
        return false;
    }
    recorder_ = std::move(started.value());
    tap->setRecorder(recorder_);
    action_->setChecked(true);
    raw_toggle_->setEnabled(false);
    label_->setText(tr("REC 0:00"));
    label_->setStyleSheet("color:#ff6b6b;font-weight:bold");
    timer_->start(kStatusPeriod_ms);
    return true;
}

void RecordControl::stop() {
    if (recorder_) {
        finish({});
    }
}

void RecordControl::poll() {
    if (!recorder_) {
        return;
    }
    const record::RecorderStatus status = recorder_->status();
    if (status.last_error) {
        finish(QString::fromStdString(status.last_error->message));
        return;
    }
    const int seconds = static_cast<int>(status.elapsed.count());
    QString text = tr("REC %1:%2 · %3")
                       .arg(seconds / 60)
                       .arg(seconds % 60, 2, 10, QLatin1Char('0'))
                       .arg(QLocale().formattedDataSize(static_cast<qint64>(status.bytes_on_disk)));
    if (status.frames_dropped > 0) {
        // Said plainly: these frames have telemetry rows but no video (the disk or the
        // encoders were slower than the camera for a while).
        text +=
            tr(" · %n video frame(s) dropped", nullptr, static_cast<int>(status.frames_dropped));
    }
    label_->setText(text);
}

void RecordControl::finish(const QString& error) {
    timer_->stop();
    QString message = error;
    QString files;
    std::uintmax_t final_bytes = 0;
    if (recorder_) {
        if (RecordingTap* tap = loop_.recordingTap()) {
            tap->setRecorder(nullptr);
        }
        if (auto done = recorder_->stop(); !done && message.isEmpty()) {
            message = QString::fromStdString(done.error().message);
        }
        const record::RecorderStatus status = recorder_->status();
        if (message.isEmpty() && status.last_error) {
            message = QString::fromStdString(status.last_error->message);
        }
        final_bytes = status.bytes_on_disk;
        files = QString::fromStdString(recorder_->stem().string());
        recorder_.reset();
    }
    action_->setChecked(false);
    raw_toggle_->setEnabled(true);
    label_->setStyleSheet({});
    if (!message.isEmpty()) {
        label_->setText(tr("not recording"));
        emit failed(tr("Recording stopped: %1").arg(message));
    } else {
        label_->setText(
            tr("saved · %1").arg(QLocale().formattedDataSize(static_cast<qint64>(final_bytes))));
        emit stopped(files);
    }
}

}  // namespace microsteer::ui
