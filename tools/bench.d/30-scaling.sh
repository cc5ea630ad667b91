#!/usr/bin/env bash
# Stage scaling: total planning time against the corridor size on generated slaloms
# (am_bench_planner --suite scaling): 0 .. 6 walls (1 .. 17 polyhedra), median and p95 of 5
# runs each, then 7, 10 and 14 walls (about 20, 29, 41 polyhedra) once each under a 20 s cap
# (the dense SLSQP grows steeply; they show where the cap is met). About 3-4 minutes.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite scaling --gates 0,1,2,3,4,5,6 --runs 5 --max-time 30 > "$BENCH_DATA/scaling_small.json"
"$BENCH_PLANNER" --suite scaling --gates 7,10,14 --runs 1 --max-time 20 > "$BENCH_DATA/scaling_large.json"
/usr/bin/python3 -c 'import json, sys; json.dump(json.load(open(sys.argv[1])) + json.load(open(sys.argv[2])), open(sys.argv[3], "w"), indent=1)' \
  "$BENCH_DATA/scaling_small.json" "$BENCH_DATA/scaling_large.json" "$BENCH_OUT/scaling.json"
progress scaling
