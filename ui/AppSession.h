#pragma once
// What the app runs: the loop port and the window on it. The window opens even when the
// devices cannot be: the loop is then stopped, the error strip says why and what to do, and
// the Source and Coils docks pick something else. main() and the start-up test share this.

#include <memory>
#include <optional>

#include "ClosedLoopPort.h"
#include "MainWindow.h"

namespace microsteer::ui {

struct AppSession {
    // Declared before the window: the window goes first (it stops the loop as it closes).
    std::unique_ptr<ClosedLoopPort> port;
    std::unique_ptr<MainWindow> window;
    // Why the devices did not open at start-up, if they did not.
    std::optional<Error> start_error;
};

// Opens the devices the settings name and starts the loop; on failure the port is stopped.
// The window is created, not shown.
AppSession openAppSession(const pipeline::PipelineSettings& settings);

}  // namespace microsteer::ui
