#!/usr/bin/env bash
# Stage closed_loop: S1 and S2-A flown through the real nodelets and the simulator (headless,
# one private ROS master per flight): planned vs flown end-effector, tracking error, final
# errors, bridge setpoint rate and longest gap. Two flights, about a minute.
source "$(dirname "$0")/stage_lib.sh"
source "$WS/devel/setup.bash"
config="$(rospack find am_bringup)/config"
for sc in s1 s2a; do
  rm -f "$BENCH_DATA/closed_loop_$sc.result.json"
  timeout 150 /usr/bin/python3 "$repo/tools/bench/closed_loop.py" --out "$BENCH_OUT" --scenario "$sc" --config-dir "$config" >&2 || true
done
/usr/bin/python3 - "$BENCH_DATA" "$BENCH_OUT/closed_loop.json" <<'PY'
import json, sys
from pathlib import Path
d = Path(sys.argv[1])
out = {}
for sc in ("s1", "s2a"):
    p = d / f"closed_loop_{sc}.result.json"
    out[sc] = json.load(open(p)) if p.exists() else {"status": "failure", "reason": "the flight script did not finish (see logs/closed_loop.log)"}
json.dump(out, open(sys.argv[2], "w"), indent=1)
PY
progress closed_loop
