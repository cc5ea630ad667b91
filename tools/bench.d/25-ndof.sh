#!/usr/bin/env bash
# Stage ndof (issue 22): arms of 2, 3 and 5 joints on S1, S2-A and the recess ($BENCH_RUNS plans
# each) and on the window and recess families made for each arm.
source "$(dirname "$0")/stage_lib.sh"
/usr/bin/python3 "$repo/tools/bench/ndof_report.py" --run --am-plan "$AM_PLAN" \
  --families "$WS/devel/lib/am_planning/am_bench_families" --repo "$repo" --runs "$BENCH_RUNS" --tmp "$BENCH_DATA" \
  > "$BENCH_OUT/ndof.json"
progress ndof
