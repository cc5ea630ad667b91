#!/usr/bin/env bash
# Bench stage "families" (issue 12): the scene-family benchmark, am_bench_families --scale 1
# (81 seeded instances: 12 windows, 12 recesses, 10 pillar forests, 15 slaloms, 8 + 8 geb079.bt
# routes (unknown space free / occupied), 8 + 8 routes on the paper's maps; both envelopes; a few minutes
# on 2 cores). Writes $BENCH_OUT/families.json; prints one progress line (the table goes to
# $BENCH_OUT/families.txt).
set -eo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
WS="${WS:-$repo/.ws}"
BENCH_OUT="${BENCH_OUT:-$WS/bench}"
mkdir -p "$BENCH_OUT"
exe="$WS/devel/lib/am_planning/am_bench_families"
[ -x "$exe" ] || { echo "families: $exe not built"; exit 1; }
start=$(date +%s)
rc=0
"$exe" --config-dir "$repo/config" --geb079 "$repo/am_mapping/test/data/geb079.bt" --scale 1 \
  --json "$BENCH_OUT/families.json" > "$BENCH_OUT/families.txt" || rc=$?
echo "families: $(grep -c '' "$BENCH_OUT/families.txt") lines, $(tail -1 "$BENCH_OUT/families.txt"), $(( $(date +%s) - start )) s -> $BENCH_OUT/families.json"
exit $rc
