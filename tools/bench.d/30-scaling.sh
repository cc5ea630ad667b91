#!/usr/bin/env bash
# Stage scaling: total planning time against the corridor size on generated slaloms
# (am_bench_planner --suite scaling): 0 .. 14 walls (1 .. about 41 polyhedra), median and p95
# of 5 runs each, in one run of the tool, under a 5 s cap per plan. The renderer reports
# t(40)/t(9) (issue 12 asks <= 5) and a power-law fit. About 1-2 minutes.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite scaling --gates 0,1,2,3,4,5,6,7,8,10,12,14 --runs 5 --max-time 5 > "$BENCH_OUT/scaling.json"
progress scaling
