#!/usr/bin/env bash
# Stage s2b: scenario s2b, polyhedron and sphere envelopes, medians of $BENCH_RUNS runs.
source "$(dirname "$0")/stage_lib.sh"
"$BENCH_PLANNER" --suite scenario --scenario s2b --runs "$BENCH_RUNS" > "$BENCH_OUT/s2b.json"
figure_data s2b polyhedron
figure_data s2b sphere
progress s2b
