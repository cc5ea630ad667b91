#!/usr/bin/env bash
# `make bench`: regenerates the published evidence (docs/results.json, docs/RESULTS.md,
# docs/figures/*.png) on this machine (Release build). Timings live here, never in unit tests.
#  1. runs every executable stage tools/bench.d/NN-<name>.sh in order (NN sorts them); each
#     prints one progress line and writes $BENCH_OUT/<name>.json (plus figure data under
#     $BENCH_OUT/data/); its stderr goes to $BENCH_OUT/logs/<name>.log;
#  2. tools/bench/render.py merges every $BENCH_OUT/*.json into docs/results.json (key = the
#     stage name) and renders docs/RESULTS.md and the figures.
# env: WS (default <repo>/.ws), BENCH_OUT (default $WS/bench; wiped first unless BENCH_STAGES
#      is set), BENCH_RUNS (runs per timed case, default 21), BENCH_STAGES ("table1 scaling":
#      run only these stages, keep the other stages' JSON), DOCS (default <repo>/docs).
# Exit 1 when a stage failed or wrote no JSON (the others still run and are rendered).
set -o pipefail
source "$(dirname "$0")/env.sh"  # repo, WS, PYENV_VERSION, ROS_HOME, ROS_LOG_DIR
export WS repo
export BENCH_OUT="${BENCH_OUT:-$WS/bench}"
export BENCH_RUNS="${BENCH_RUNS:-21}"
DOCS="${DOCS:-$repo/docs}"
[ -z "${BENCH_STAGES:-}" ] && rm -rf "$BENCH_OUT"
mkdir -p "$BENCH_OUT/data" "$BENCH_OUT/logs"
status=0
t0=$(date +%s)
for stage in "$repo"/tools/bench.d/[0-9][0-9]-*.sh; do
  [ -x "$stage" ] || continue
  name="$(basename "$stage" .sh)"
  name="${name#[0-9][0-9]-}"
  if [ -n "${BENCH_STAGES:-}" ] && [[ " $BENCH_STAGES " != *" $name "* ]]; then continue; fi
  rm -f "$BENCH_OUT/$name.json"
  s=$(date +%s)
  if ! "$stage" 2> "$BENCH_OUT/logs/$name.log"; then
    echo "bench: stage $name FAILED after $(( $(date +%s) - s )) s; last lines of $BENCH_OUT/logs/$name.log:"
    tail -5 "$BENCH_OUT/logs/$name.log"
    status=1
  elif [ ! -s "$BENCH_OUT/$name.json" ]; then
    echo "bench: stage $name wrote no $BENCH_OUT/$name.json"
    status=1
  fi
done
echo "bench: stages done in $(( $(date +%s) - t0 )) s; rendering $DOCS"
/usr/bin/python3 "$repo/tools/bench/render.py" --bench-out "$BENCH_OUT" --docs "$DOCS" --runs "$BENCH_RUNS" || status=1
exit $status
