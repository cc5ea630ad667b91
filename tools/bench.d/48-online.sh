#!/usr/bin/env bash
# Stage online (issue 18 §7): flights from an empty map with the simulated camera and lidar
# (am_bench_online). AM_BENCH_ONLINE_WORLDS (default 100) seeded random worlds of
# am_bench_random_worlds' kind plus AM_BENCH_ONLINE_FAMILIES (default 4) each of the window, recess
# and slalom families; each flown closed loop in simulated time (sensor at its config/sensor.yaml
# mount -> ray insertion into a 0.1 m map that starts unknown except a 1.0 m free bubble at the
# start -> RecedingHorizon with config/planning.yaml online/ -> the bridge's sampler -> the
# simulator), solve times measured on the wall clock and charged to simulated time, and once on
# the known map as the baseline. online.json: {camera, lidar} each with worlds, success_rate (% of
# the worlds the known-map planner solves), contacts (flights whose flown hull, simulated attitude
# + joints, touched a true box), committed_into_unknown (accepted committed trajectories whose
# swept hull, every 5 ms with margin 0, meets a cell not known free in the map they were committed
# on), t_ratio_median (arrival online / known map), replans_per_flight, replan_ms_p50 / p95 (plan +
# commitment, wall clock), insert_ms_p95, sensor_ms_p95, by_heading (start yaw within 45 deg of
# the goal direction or not), by_family, outcomes; plus targets. Figures from
# data/online_snapshot.json (map growth along AM_BENCH_ONLINE_SNAPSHOT, camera) and
# data/online_flights.json (replan times), rendered by tools/bench/online_report.py.
# Cost (2-core machine, f1dd31d): 20 random worlds take 129 s with the camera on 2 threads and
# 258 s with the lidar on 1 thread (known-map baseline included), so the default 100 + 4 x 3
# worlds with both sensors is about 25 min; AM_BENCH_ONLINE_WORLDS=20 AM_BENCH_ONLINE_FAMILIES=1
# for a quick run.
source "$(dirname "$0")/stage_lib.sh"
"$WS/devel/lib/am_planning/am_bench_online" --config-dir "$repo/config" --seed 1 --sensor both --threads 2 \
  --worlds "${AM_BENCH_ONLINE_WORLDS:-100}" --families "${AM_BENCH_ONLINE_FAMILIES:-4}" \
  --json "$BENCH_OUT/online.json" --flights-json "$BENCH_DATA/online_flights.json" \
  --snapshot "${AM_BENCH_ONLINE_SNAPSHOT:-slalom_3000}" --snapshot-json "$BENCH_DATA/online_snapshot.json" \
  > "$BENCH_DATA/online.txt"
# The issue's own scenes (S1, S2-A, a window, a recess, a wall behind a corner) flown the same
# way, one flight per sensor each (data/online_scenes.json, a table in RESULTS.md).
scenes=()
for s in s1 s2a window recess occluded; do scenes+=(--scenario "$repo/config/scenarios/$s.yaml"); done
"$WS/devel/lib/am_planning/am_bench_online" --config-dir "$repo/config" --sensor both --threads 2 \
  --worlds 0 --families 0 "${scenes[@]}" --flights-json "$BENCH_DATA/online_scenes.json" \
  > "$BENCH_DATA/online_scenes.txt"
progress online
