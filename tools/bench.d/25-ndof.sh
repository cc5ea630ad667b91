#!/usr/bin/env bash
# Stage ndof (issue 22): arms of 2, 3 and 5 joints on S1, S2-A and the recess, $BENCH_RUNS plans each.
source "$(dirname "$0")/stage_lib.sh"
/usr/bin/python3 "$repo/tools/bench/ndof_report.py" --run --am-plan "$AM_PLAN" --repo "$repo" --runs "$BENCH_RUNS" > "$BENCH_OUT/ndof.json"
progress ndof
