#!/usr/bin/env bash
# Stage table1: scenario s1, polyhedron and sphere envelopes, medians of $BENCH_RUNS runs.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite scenario --scenario s1 --runs "$BENCH_RUNS" > "$BENCH_OUT/table1.json"
figure_data s1 polyhedron
figure_data s1 sphere
progress table1
