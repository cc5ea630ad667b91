#!/usr/bin/env bash
# Stage table3: the paper's weight ablation on S2-A (5 weight rows), medians of 5 runs.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite table3 --runs 5 > "$BENCH_OUT/table3.json"
progress table3
