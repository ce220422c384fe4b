#pragma once
// The record button: starts a pipeline::SnapshotRecorder on the loop's RecordingTap, shows the
// elapsed time and the size on disk while recording, and reports a recorder error (unwritable
// folder, disk full) through `failed` after stopping the recording; the loop carries on.

#include <QObject>
#include <QString>

#include <memory>

#include "LoopPort.h"

class QAction;
class QLabel;
class QTimer;

namespace microsteer::pipeline {
class SnapshotRecorder;
}

namespace microsteer::ui {

class RecordControl : public QObject {
    Q_OBJECT
  public:
    RecordControl(LoopPort& loop, QWidget* parent);
    ~RecordControl() override;

    QAction* action() const { return action_; }
    QLabel* label() const { return label_; }
    // Where recordings go (default: the Movies folder's microsteer/).
    void setFolder(const QString& folder) { folder_ = folder; }
    QString folder() const { return folder_; }
    bool isRecording() const { return recorder_ != nullptr; }

    bool start();
    void stop();

  signals:
    void failed(const QString& message);
    void stopped(const QString& files);

  private:
    void poll();
    void finish(const QString& error);

    LoopPort& loop_;
    QString folder_;
    QAction* action_{nullptr};
    QLabel* label_{nullptr};
    QTimer* timer_{nullptr};
    std::shared_ptr<pipeline::SnapshotRecorder> recorder_;
};

}  // namespace microsteer::ui
