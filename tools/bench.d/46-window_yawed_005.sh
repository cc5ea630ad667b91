#!/usr/bin/env bash
# Stage window_yawed_005 (issue 19): the yawed-window family (openings 0.8, 0.9, 1.0, 1.2 m x
# 0.8 m, wall yaw k pi/16 for k = 0..15) at 0.05 m; the 0.1 m run is in the families stage.
# Under a minute on one core.
source "$(dirname "$0")/stage_lib.sh"
"$WS/devel/lib/am_planning/am_bench_families" --config-dir "$repo/config" --family window_yawed --resolution 0.05 \
  --json "$BENCH_OUT/window_yawed_005.json" > "$BENCH_DATA/window_yawed_005.txt"
progress window_yawed_005
