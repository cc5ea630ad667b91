# Sourced by the stages in tools/bench.d (run by tools/bench.sh, which exports WS, repo,
# BENCH_OUT, BENCH_RUNS): the tool paths and the one progress line of a stage.
set -eo pipefail
BENCH_PLANNER="$WS/devel/lib/am_planning/am_bench_planner"
AM_PLAN="$WS/devel/lib/am_planning/am_plan"
BENCH_DATA="$BENCH_OUT/data"
mkdir -p "$BENCH_DATA"
stage_started=$(date +%s)
# progress NAME: one line "NAME: <summary of $BENCH_OUT/NAME.json> (N s)".
progress() {
  echo "$1: $(/usr/bin/python3 "$repo/tools/bench/render.py" --summary "$BENCH_OUT/$1.json") ($(( $(date +%s) - stage_started )) s)"
}
# figure_data SCENARIO ENVELOPE: trajectory CSV and scene geometry for the figures.
figure_data() {
  "$AM_PLAN" --scenario "$repo/config/scenarios/$1.yaml" --envelope "$2" --max-time 10 \
    --csv "$BENCH_DATA/$1_$2.csv" --geometry "$BENCH_DATA/$1_$2.geometry.json" --snapshots 6 > "$BENCH_DATA/$1_$2.plan.json" || true
}
