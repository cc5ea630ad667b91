#!/usr/bin/env bash
# Stage table4: the time-weight sweep on S2-A, l4 = 1 .. 1e-4 (5 values), medians of 5 runs.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite table4 --l4 1,0.1,0.01,0.001,0.0001 --runs 5 > "$BENCH_OUT/table4.json"
progress table4
