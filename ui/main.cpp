// The desktop app's composition root: parse the command line, open the devices, start the
// loop, show the window (also when the devices do not open: the window says why and the loop
// waits stopped). Closing the window stops the loop (coils to zero, threads joined).
#include <QApplication>
#include <QScreen>
#include <QTimer>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "AppOptions.h"
#include "AppSession.h"
#include "LastSession.h"
#include "TerminationSignals.h"
#include "Theme.h"
#include "microsteer/pipeline/SettingsJson.h"

using namespace microsteer;

namespace {

// The exit status when the app must not start (a usage error, or --help answered); nothing
// when it goes on with the options filled in.
std::optional<int> parseCommandLine(int argc, char** argv, ui::AppOptions& options) {
    try {
        options = ui::parseAppOptions(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const ui::AppUsageError& e) {
        std::cerr << "microsteer: " << e.what() << "\n";
        return 2;
    }
    if (options.help) {
        std::cout << ui::appUsage();
        return 0;
    }
    return std::nullopt;
}

// Where the app starts without --config: where the last session left off.
pipeline::PipelineSettings recalledSettings() {
    pipeline::PipelineSettings settings;
    ui::RecalledSession last = ui::recallSession();
    if (last.settings) {
        settings = *last.settings;
    } else {
        if (!last.problem.empty())
            std::cerr << "microsteer: " << last.problem << "\n";
        // A new session's simulated sample is a chamber: the robot stays in view (the
        // Source panel turns the walls off).
        settings.simulation.chamber_walls = true;
    }
    return settings;
}

// The session's settings from the options; nothing (and the reason on stderr) when --config
// cannot be read.
std::optional<pipeline::PipelineSettings> buildSettings(const ui::AppOptions& options) {
    // An explicit --config wins; otherwise the app starts where the last session left off.
    pipeline::PipelineSettings settings;
    if (options.config) {
        Result<pipeline::PipelineSettings> loaded = pipeline::settingsFromJsonFile(*options.config);
        if (!loaded) {
            std::cerr << "microsteer: --config " << *options.config << ": "
                      << loaded.error().message << "\n";
            return std::nullopt;
        }
        settings = loaded.value();
    } else {
        settings = recalledSettings();
    }
    if (options.source)
        settings.source.spec = *options.source;
    if (options.coils)
        settings.coils.spec = *options.coils;
    // On screen the simulated microscope runs at its frame rate, like a camera, and a recording
    // plays at the rate it was filmed.
    settings.simulation.realtime = true;
    settings.source.play_at_frame_rate = true;
    return settings;
}

ui::AppSession openSession(const pipeline::PipelineSettings& settings,
                           const ui::AppOptions& options) {
    ui::AppSession session = ui::openAppSession(settings);
    // Also on the terminal, for whoever started the app from a shell.
    QObject::connect(session.window.get(), &ui::MainWindow::devicesFailed,
                     [](const QString& message) {
                         std::cerr << "microsteer: " << message.toStdString() << "\n";
                     });
    // A gamepad is optional: none attached, or SDL not starting, is a line in the Control panel.
    if (options.gamepad)
        session.window->startGamepad();
    return session;
}

// Shows the window and runs the event loop until it quits; with --quit-after, closes the
// window then (after saving the --screenshot). Returns the exit status.
int runWindow(QApplication& app, ui::MainWindow& window, const ui::AppOptions& options) {
    int status = 0;
    window.show();
    if (options.quit_after_s) {
        const int after_ms = static_cast<int>(std::lround(*options.quit_after_s * 1000.0));
        QTimer::singleShot(after_ms, &window, [&] {
            if (options.screenshot) {
                window.refresh();
                if (!window.grab().save(QString::fromStdString(*options.screenshot))) {
                    std::cerr << "microsteer: cannot write the screenshot " << *options.screenshot
                              << "\n";
                    status = 1;
                }
            }
            window.close();
        });
    }
    const int qt_status = app.exec();
    if (status == 0)
        status = qt_status;
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    // Before any thread exists, so that only the watcher below ever receives them.
    ui::blockTerminationSignals();
    ui::AppOptions options;
    if (const std::optional<int> exit_status = parseCommandLine(argc, argv, options))
        return *exit_status;

    // Before the QApplication, so QSettings finds the remembered session and a bad --config is
    // reported even where no display could be opened.
    QApplication::setOrganizationName("microsteer");
    QApplication::setApplicationName("microsteer");
    const std::optional<pipeline::PipelineSettings> settings = buildSettings(options);
    if (!settings)
        return 2;

    QApplication app(argc, argv);
    ui::applyInstrumentTheme(app);
    // Quitting the event loop runs the normal shutdown below (coils to zero, threads joined).
    ui::TerminationSignalWatcher termination_watcher(
        [&app](int) { QMetaObject::invokeMethod(&app, "quit", Qt::QueuedConnection); });

    ui::AppSession session = openSession(*settings, options);
    const int status = runWindow(app, *session.window, options);
    session.window.reset();
    session.port->stop();
    return status;
}
