#!/usr/bin/env bash
# Configures and builds microsteer. Used by run.sh and test.sh.
#   scripts/build.sh [--sanitize] [--build-dir DIR]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

sanitize=0
build_dir=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sanitize) sanitize=1 ;;
    --build-dir) build_dir="$2"; shift ;;
    *) echo "build.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done

cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=Release)
if [[ $sanitize -eq 1 ]]; then
  build_dir=${build_dir:-$here/build-sanitize}
  cmake_args=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMICROSTEER_SANITIZE=ON -DMICROSTEER_BUILD_BENCH=OFF)
else
  build_dir=${build_dir:-$here/build}
fi
if [[ "${CI:-}" == "true" ]]; then
  cmake_args+=(-DMICROSTEER_WERROR=ON)
fi

cmake -S "$here" -B "$build_dir" "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
