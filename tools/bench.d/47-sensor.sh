#!/usr/bin/env bash
# Stage sensor: the cost of one frame of the simulated onboard sensor (am_bench_sensor) at
# config/sensor.yaml's defaults, camera (160 x 120 rays) and lidar (360 x 16), in the scenario
# worlds and in geb079.bt's voxels, from 200 seeded poses each; target <= 10 ms per frame. And
# the insertion of each frame into a map that starts unknown (OccupancyMap::insertCloud at
# 0.1 m); targets (issue 18) insertion p95 <= 20 ms per camera frame, <= 40 ms per lidar frame.
source "$(dirname "$0")/stage_lib.sh"
"$WS/devel/lib/am_planning/am_bench_sensor" --config-dir "$repo/config" --frames 200 \
  --geb079 "$repo/am_mapping/test/data/geb079.bt" > "$BENCH_OUT/sensor.json"
progress sensor
