#!/usr/bin/env bash
# Builds microsteer and runs every test with ctest. Exit status is ctest's.
#   scripts/test.sh              plain Release build in build/
#   scripts/test.sh --sanitize   AddressSanitizer + UBSan build in build-sanitize/
# Real microscopy data: set MICROSTEER_REAL_DATA to ../shared/data (tests skip without it).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

build_args=()
build_dir=$here/build
if [[ "${1:-}" == "--sanitize" ]]; then
  build_args+=(--sanitize)
  build_dir=$here/build-sanitize
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$here/tests/sanitizer/lsan.supp:print_suppressions=0"
elif [[ $# -gt 0 ]]; then
  echo "test.sh: unknown argument $1 (only --sanitize)" >&2
  exit 2
fi

"$here/scripts/deps.sh"
"$here/scripts/build.sh" "${build_args[@]}"

export QT_QPA_PLATFORM=offscreen
cd "$build_dir"
set +e
ctest --output-on-failure --parallel "$(nproc)" --timeout 300
status=$?
set -e
exit $status
