#!/usr/bin/env bash
# Stage speed (issue 20): the speed targets measured side by side in one run (docs/results.json
# key `speed`): S1, S2-A and S2-B (am_bench_planner --suite scenario, medians of max(21,
# $BENCH_RUNS) runs), slaloms of 3, 4, 12 and 14 walls (8 .. 41 polyhedra, --suite scaling, same
# runs) for the 40-polyhedron median and t(40)/t(9), the 36 in-flight replans (--suite replan),
# corridors on 60 geb079.bt routes (am_bench_mapping --routes 60), and the success rates of this
# run's families stage (it runs before this one) against the commit the issue starts from
# (tools/bench/speed_reference.json). About 2 minutes.
source "$(dirname "$0")/stage_lib.sh"
runs=$(( BENCH_RUNS > 21 ? BENCH_RUNS : 21 ))
for scene in s1 s2a s2b; do
  "$BENCH_PLANNER" --suite scenario --scenario "$scene" --runs "$runs" > "$BENCH_DATA/speed_$scene.json"
done
"$BENCH_PLANNER" --suite scaling --gates 3,4,12,14 --runs "$runs" --max-time 5 > "$BENCH_DATA/speed_slalom.json"
lead=$(/usr/bin/python3 -c 'import sys, yaml; print(float(yaml.safe_load(open(sys.argv[1]))["replan_lead_time"]))' "$repo/config/planning.yaml")
"$BENCH_PLANNER" --suite replan --lead-time "$lead" > "$BENCH_DATA/speed_replan.json"
"$WS/devel/lib/am_mapping/am_bench_mapping" --config-dir "$repo/config" --repeat 1 --routes 60 \
  --geb079 "$repo/am_mapping/test/data/geb079.bt" > "$BENCH_DATA/speed_geb079.txt"
/usr/bin/python3 "$repo/tools/bench/speed_report.py" --data "$BENCH_DATA" --families "$BENCH_OUT/families.json" \
  --reference "$repo/tools/bench/speed_reference.json" > "$BENCH_OUT/speed.json"
progress speed
