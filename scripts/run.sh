#!/usr/bin/env bash
# Installs what is needed, builds (Release) into build/, and starts the desktop app on the
# simulated microscope. Extra arguments go to the app (microsteer --help lists them).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

"$here/scripts/deps.sh"
"$here/scripts/build.sh"

if [[ -z "${DISPLAY:-}" && -z "${WAYLAND_DISPLAY:-}" && -z "${QT_QPA_PLATFORM:-}" ]]; then
  echo "run.sh: no display; run under a virtual one with: xvfb-run -a scripts/run.sh" \
       "(or headless: build/src/cli/microsteer-cli run --source sim --duration 10)"
  exit 1
fi
exec "$here/build/ui/microsteer" "$@"
