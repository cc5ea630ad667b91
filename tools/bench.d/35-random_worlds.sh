#!/usr/bin/env bash
# Stage random_worlds (issue 11): the safety sweep. 2,000 seeded random box worlds in the S2
# map (3-8 boxes off the voxel grid, half of them yawed; random free starts; end-effector goals
# with no, fixed and range directions), polyhedron and sphere envelopes, default planner caps
# (2 s). Every success is re-checked by the exact audit every 10 ms (hull vs the boxes
# themselves and vs the occupied voxels); `unsafe_successes` must be 0 (the stage fails
# otherwise). About 3-5 minutes on 2 cores (AM_BENCH_RANDOM_WORLDS=N for another size).
source "$(dirname "$0")/stage_lib.sh"
"$WS/devel/lib/am_planning/am_bench_random_worlds" --worlds "${AM_BENCH_RANDOM_WORLDS:-2000}" --seed 1 \
  --envelope both --threads 2 --json "$BENCH_OUT/random_worlds.json" > "$BENCH_DATA/random_worlds.txt"
progress random_worlds
