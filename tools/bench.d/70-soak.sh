#!/usr/bin/env bash
# Stage soak (issue 10 section 6): 300 consecutive goals through the whole headless S2-A stack
# (simulator, mapping, planning, bridge) on a private ROS master, in simulated time running up
# to 8 x faster than real time (the simulator drives /clock: headless.launch time_scale:=8):
# random seeded end-effector hops in all three direction modes, every 10th goal infeasible.
# One result per goal, successes flown and within 5 cm, no hull contact (am_flown_contact on
# every odometry sample), manager RSS growth < 10 % from goal 50 to 300. About 4-5 minutes.
source "$(dirname "$0")/stage_lib.sh"
source "$WS/devel/setup.bash"
config="$(rospack find am_bringup)/config"
rm -f "$BENCH_OUT/soak.json"
timeout 600 /usr/bin/python3 "$repo/tools/bench/soak.py" --out "$BENCH_OUT" --config-dir "$config" \
  --goals "${SOAK_GOALS:-300}" --seed 1 --time-scale "${SOAK_TIME_SCALE:-8}" >&2 || true
[ -f "$BENCH_OUT/soak.json" ] || echo '{"status": "fail", "failures": ["soak.py did not finish (timeout 600 s)"]}' > "$BENCH_OUT/soak.json"
progress soak
