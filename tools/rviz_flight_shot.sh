#!/usr/bin/env bash
# A screenshot of RViz (rviz/demo.rviz, off-screen) while the closed loop flies a scenario:
#   tools/rviz_flight_shot.sh OUT.png SCENARIO.yaml [URDF ARM_CONFIG]
# e.g. the 5-DoF arm on S2-A (docs/screenshots/arm5_s2a_rviz.png):
#   tools/rviz_flight_shot.sh docs/screenshots/arm5_s2a_rviz.png config/scenarios/arms/s2a_arm5.yaml \
#     config/arms/arm5.urdf config/arms/arm5.yaml
# Starts headless.launch (with urdf_file / arm_config when given), sends the scenario's goal
# (send_scenario_goal.py --wait, whose outcome it prints) and captures once the plan's
# trajectory, corridor and the live robot are drawn (test/rviz_harness.py). Needs a built
# workspace and no other roscore on this machine's default port.
set -eo pipefail
source "$(dirname "$0")/env.sh"
source "$WS/devel/setup.bash"
[ $# -eq 2 ] || [ $# -eq 4 ] || { echo "usage: $0 OUT.png SCENARIO.yaml [URDF ARM_CONFIG]" >&2; exit 2; }
out="$(realpath -m "$1")" scenario="$(realpath "$2")"
args=(scenario_file:="$scenario")
[ $# -eq 4 ] && args+=(urdf_file:="$(realpath "$3")" arm_config:="$(realpath "$4")")
mkdir -p "$(dirname "$out")" "$WS/shot"
roslaunch am_bringup headless.launch "${args[@]}" > "$WS/shot/launch.log" 2>&1 &
launch=$!
trap 'kill -INT $launch 2>/dev/null; wait $launch 2>/dev/null || true' EXIT
/usr/bin/python3 "$repo/am_bringup/scripts/send_scenario_goal.py" --scenario "$scenario" --wait --timeout 60 > "$WS/shot/goal.log" 2>&1 &
goal=$!
# Trajectory light orange, corridor pale aqua, live robot red (config/planning.yaml visualization/).
/usr/bin/python3 "$repo/test/rviz_harness.py" --config "$repo/rviz/demo.rviz" --out "$out" \
  --expect 255,179,102 --expect 140,255,217 --expect 230,38,38 --timeout 90
wait $goal && status=0 || status=$?
cat "$WS/shot/goal.log"
exit $status
