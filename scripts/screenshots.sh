#!/usr/bin/env bash
# Regenerates the user guide's screenshots (docs/images/) under a virtual X display:
#   - the real app (microsteer --screenshot) for the main window and a start-up failure;
#   - the real window on the real loop and devices, driven by the GUI tests that provoke each
#     state (WindowTruthTest: stopped, failed Connect, stalled, emergency stop, each plot tab;
#     ClosedLoopWindowTest: a whole session, the event log), which save into $MICROSTEER_SCREENSHOTS.
#   scripts/screenshots.sh [BUILD_DIR]     (default: build; needs xvfb-run, scripts/deps.sh)
# Look at every picture after running it: docs/user-guide.md describes what each shows.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
out=$root/docs/images
app=$build/ui/microsteer
for exe in "$app" "$build/tests/gui/gui_window_truth" "$build/tests/gui/gui_closed_loop_window" \
  "$build/tests/gui/gui_field_modes" "$build/tests/gui/gui_gamepad"; do
  [[ -x $exe ]] || { echo "screenshots: $exe is not built (ninja -C $build)" >&2; exit 1; }
done
mkdir -p "$out"
# The app remembers layouts and sessions: start from a clean slate, never the user's own.
config=$(mktemp -d)
trap 'rm -rf "$config"' EXIT
export XDG_CONFIG_HOME=$config
unset QT_QPA_PLATFORM  # the virtual X display, not Qt's offscreen platform
display() { xvfb-run -a -s "-screen 0 1600x1000x24" "$@"; }

display "$app" --screenshot "$out/main-window.png" --quit-after 4
display "$app" --source file:/nonexistent/microsteer/run.avi \
  --screenshot "$out/start-up-failure.png" --quit-after 3
MICROSTEER_SCREENSHOTS=$out display "$build/tests/gui/gui_window_truth" -silent
# The Control dock's field modes (manual compass, rolling, a loaded script), on a fake loop.
MICROSTEER_SCREENSHOTS=$out display "$build/tests/gui/gui_field_modes" -silent
# The Control dock in manual mode with a (virtual) gamepad's stick pointing the field.
MICROSTEER_SCREENSHOTS=$out display "$build/tests/gui/gui_gamepad" -silent
# Clicking the fast-running simulated robot through a real X server can miss: try up to 3 times.
for attempt in 1 2 3; do
  MICROSTEER_SCREENSHOTS=$out display "$build/tests/gui/gui_closed_loop_window" -silent \
    sessionThroughTheGuiArrives eventLogShowsTheArm && break
  [[ $attempt -lt 3 ]] || exit 1
done
ls -l "$out"
