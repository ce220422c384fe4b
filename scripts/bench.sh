#!/usr/bin/env bash
# Builds Release into build/ and runs every Google Benchmark program in bench/.
# Real-data cases need MICROSTEER_REAL_DATA (e.g. ../shared/data); they skip without it.
#   scripts/bench.sh [FILTER]   FILTER: a regex passed as --benchmark_filter
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/deps.sh"
"$here/scripts/build.sh"
filter=${1:-.}
status=0
for b in "$here"/build/bench/bench_*; do
  [[ -x "$b" ]] || continue
  echo "== $(basename "$b")"
  "$b" --benchmark_filter="$filter" || status=1
done
exit $status
