#!/usr/bin/env bash
# Prints the speed figures of the stack (Release build): mapping/corridor and planner benchmarks.
# Timings live here, never in unit tests (these machines are noisy).
set -eo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
WS="${WS:-$repo/.ws}"
status=0
run() {
  local exe="$1"; shift
  if [ -x "$exe" ]; then
    echo "== $(basename "$exe")"
    "$exe" "$@" || status=1
  else
    echo "== $(basename "$exe"): not built"; status=1
  fi
}
run "$WS/devel/lib/am_mapping/am_bench_mapping" --config-dir "$repo/config" --geb079 "$repo/am_mapping/test/data/geb079.bt"
run "$WS/devel/lib/am_planning/am_bench_planner" --config-dir "$repo/config" --runs 21
exit $status
