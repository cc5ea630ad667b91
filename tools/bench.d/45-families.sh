#!/usr/bin/env bash
# Stage families (issue 12): the scene-family benchmark, am_bench_families --scale 1: 213
# instances, each feasible by construction (12 windows, 64 yawed windows of issue 19 (0.8-1.2 m,
# wall yaw k pi/16), 12 recesses of issue 19 at their smallest with 3 cm to the true boxes, 12 shelf-bay recesses, 8 + 8 + 8
# recesses the hull enters (deep bay, hole through a wall, under a table), 10 pillar
# forests, 15 slaloms k=1..15, 24 geb079.bt routes with unknown space free and 24 drawn in
# its observed free space with unknown space occupied, 8 + 8 routes on the paper's two maps),
# polyhedron and sphere envelopes, default planner caps (2 s); every success re-checked by the
# exact audit every 10 ms. About 2-4 minutes on 2 cores. The table goes to $BENCH_OUT/data/families.txt.
source "$(dirname "$0")/stage_lib.sh"
rc=0
"$WS/devel/lib/am_planning/am_bench_families" --config-dir "$repo/config" \
  --geb079 "$repo/am_mapping/test/data/geb079.bt" --scale 1 --json "$BENCH_OUT/families.json" \
  > "$BENCH_DATA/families.txt" || rc=$?
# The family table also stands alone in docs/ (issue 12), beside results.json.
[ -s "$BENCH_OUT/families.json" ] && cp "$BENCH_OUT/families.json" "${DOCS:-$repo/docs}/families.json"
progress families
exit $rc
