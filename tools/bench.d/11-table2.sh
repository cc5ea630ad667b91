#!/usr/bin/env bash
# Stage table2: scenario s2a, polyhedron and sphere envelopes, medians of $BENCH_RUNS runs.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite scenario --scenario s2a --runs "$BENCH_RUNS" > "$BENCH_OUT/table2.json"
figure_data s2a polyhedron
figure_data s2a sphere
progress table2
