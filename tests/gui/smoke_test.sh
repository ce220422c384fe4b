#!/usr/bin/env bash
# Starts the real microsteer executable under a virtual X display on the simulated microscope
# for a few seconds, and checks its exit status and the screenshot it saves.
#   smoke_test.sh <microsteer executable> <output folder>
set -euo pipefail
app=$1
out=$2
mkdir -p "$out"
shot="$out/smoke.png"
rm -f "$shot"
# --help and a bad flag first: no display needed for either.
"$app" --help >/dev/null
set +e
"$app" --no-such-flag 2>/dev/null
status=$?
set -e
if [[ $status -ne 2 ]]; then
  echo "smoke: a bad flag should exit 2, got $status" >&2
  exit 1
fi
unset QT_QPA_PLATFORM
# The app remembers its layout and panel values: keep the user's own config out of this.
export XDG_CONFIG_HOME="$out/config"
rm -rf "$XDG_CONFIG_HOME"
xvfb-run -a -s "-screen 0 1600x1000x24" "$app" --screenshot "$shot" --quit-after 3
python3 - "$shot" <<'PY'
import struct, sys, zlib
# A PNG header and IHDR check without extra packages: the window is at least 800x600.
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
w, h = struct.unpack(">II", data[16:24])
assert w >= 800 and h >= 600, f"screenshot too small: {w}x{h}"
print(f"smoke: screenshot {w}x{h} ok")
PY
# SIGTERM and SIGINT end the app through its normal shutdown: exit status 0, not killed (143/130).
for sig in TERM INT; do
  set +e
  timeout 30 xvfb-run -a -s "-screen 0 1600x1000x24" sh -c \
    '"$1" & pid=$!; sleep 2; kill -'"$sig"' $pid; wait $pid' sh "$app"
  status=$?
  set -e
  if [[ $status -ne 0 ]]; then
    echo "smoke: SIG$sig should end the app cleanly (exit 0), got $status" >&2
    exit 1
  fi
  echo "smoke: SIG$sig clean exit ok"
done
