#!/usr/bin/env bash
# Installs exactly the Debian packages microsteer needs to build, test and run.
# Idempotent: installs only what is missing, runs apt-get update at most once.
#   scripts/deps.sh           install what is missing
#   scripts/deps.sh --list    print the packages, one a line, and install nothing
#                             (e.g. fresh-deps-check BUILD_DIR $(scripts/deps.sh --list))
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config git
  # libraries
  # qt6-svg-dev: a plot saves as SVG (QSvgGenerator); bookworm's name for what newer Debian
  # calls libqt6svg6-dev. The plots are drawn with QPainter, so neither Qt Charts nor the
  # Qt6OpenGL package its CMake files required is needed any more.
  qt6-base-dev qt6-svg-dev
  # OpenCVConfig.cmake ships only in libopencv-dev; we link core, imgproc, videoio, imgcodecs
  # (and features2d in bench/ for the SimpleBlobDetector baseline), never highgui.
  libopencv-dev
  libeigen3-dev libusb-1.0-0-dev libaravis-dev nlohmann-json3-dev
  # the recorder writes and reads its videos through FFmpeg's own libraries: each frame with
  # its capture time (cv::VideoWriter has no timestamps), flushed per frame so a kill -9
  # leaves a playable file; Debian's libavcodec has libx264, ffv1 and mjpeg
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
  # the gamepad (src/input): SDL2's game-controller subsystem, polled without a window; its
  # virtual joysticks let the tests run a pad on a machine with no /dev/input (SDL >= 2.24)
  libsdl2-dev
  # microsteer-cli's front end decodes PNG and TIFF itself (libtiff >= 4.5 for per-file error
  # handlers), so that a batch of `detect` calls does not load OpenCV's codec libraries each
  libpng-dev libtiff-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # a display for the GUI smoke test and screenshots, and fonts so text renders (the xcb
  # platform plugin comes with qt6-base-dev's qt6-qpa-plugins); python3 reads the smoke
  # test's PNG (it arrives through other packages too, but the test should not rely on that)
  xvfb xauth fonts-dejavu-core python3
  # formatting
  clang-format
  # fuzzing (scripts/fuzz.sh, run by CI): clang with libFuzzer and its sanitizer runtimes
  clang-14 libclang-rt-14-dev
  # the lab board's firmware (scripts/build-firmware.sh, run by CI; docs/firmware.md): avr-g++
  # (GCC 5.4, hence the portable code's C++14), the C library and headers for the ATmega2560,
  # and avr-objcopy/avr-size. Flashing needs avrdude too, on the lab's machine only.
  gcc-avr avr-libc binutils-avr
  # simavr's ATmega2560 runs that firmware's .elf in tests/integration/firmware_sim
  libsimavr-dev
)

if [[ "${1:-}" == "--list" ]]; then
  printf '%s\n' "${packages[@]}"
  exit 0
elif [[ $# -gt 0 ]]; then
  echo "deps.sh: unknown argument $1 (only --list)" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  sudo_cmd=(sudo)
else
  sudo_cmd=()
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
