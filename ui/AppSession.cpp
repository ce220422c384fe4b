#include "AppSession.h"

#include "SnapshotScene.h"

namespace microsteer::ui {

AppSession openAppSession(const pipeline::PipelineSettings& settings) {
    AppSession session;
    session.port = ClosedLoopPort::stopped(settings);
    if (Result<void> started = session.port->restart(settings); !started) {
        session.start_error = started.error();
    }
    session.window = std::make_unique<MainWindow>(*session.port, buildSnapshotScene);
    session.window->setSelectRadius_um(settings.tracking.select_radius_um);
    if (session.start_error) {
        session.window->showStartFailure(QString::fromStdString(settings.source.spec),
                                         QString::fromStdString(settings.coils.spec),
                                         QString::fromStdString(session.start_error->message));
    }
    return session;
}

}  // namespace microsteer::ui
