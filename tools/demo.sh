#!/usr/bin/env bash
# `make demo`: flies Scenario 1 in simulation through the whole stack (simulator + mapping +
# planning + bridge in one nodelet manager), sends the scenario's end-effector goal, waits for
# the simulated end-effector to settle and prints plan time, arrival time and the final
# end-effector position and direction errors. Exit 0 on success, non-zero on failure.
#   env: WS (default <repo>/.ws), SCENARIO (s1), GUI=1 (RViz; default when $DISPLAY is set),
#        ENVELOPE (polyhedron | sphere), ROS_PORT (default: a free port),
#        HOLD=1 (with RViz: keep the stack up after the flight until Ctrl-C)
set -eo pipefail
source "$(dirname "$0")/env.sh"  # repo, WS, PYENV_VERSION, ROS_HOME, ROS_LOG_DIR
SCENARIO="${SCENARIO:-s1}"
ENVELOPE="${ENVELOPE:-polyhedron}"
[ -f "$WS/devel/setup.bash" ] || { echo "demo: $WS/devel/setup.bash missing: run 'make build' first"; exit 1; }
source "$WS/devel/setup.bash"

# A private master so the demo never collides with another ROS system on this machine.
port="${ROS_PORT:-$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}"
export ROS_MASTER_URI="http://localhost:$port"

gui=false
if [ "${GUI:-}" = "1" ] || { [ -z "${GUI:-}" ] && [ -n "${DISPLAY:-}" ]; }; then gui=true; fi
launch_log="$WS/demo_launch.log"
if $gui; then
  echo "demo: scenario $SCENARIO with RViz (master port $port, log $launch_log)"
  roslaunch -p "$port" am_bringup demo.launch scenario:="$SCENARIO" gui:=true > "$launch_log" 2>&1 &
else
  echo "demo: scenario $SCENARIO, headless (master port $port, log $launch_log; GUI=1 for RViz)"
  roslaunch -p "$port" am_bringup headless.launch scenario:="$SCENARIO" > "$launch_log" 2>&1 &
fi
launch_pid=$!
cleanup() {
  if kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$launch_pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$launch_pid" 2>/dev/null || true
  fi
}
trap cleanup EXIT

scenario_file="$(rospack find am_bringup)/config/scenarios/$SCENARIO.yaml"
for _ in $(seq 100); do rosparam get /run_id > /dev/null 2>&1 && break; sleep 0.2; done  # master up
set +e
timeout 90 rosrun am_bringup send_scenario_goal.py --scenario "$scenario_file" --envelope "$ENVELOPE" --wait --timeout 30
rc=$?
set -e
if [ $rc -ne 0 ]; then
  echo "demo: FAILED (exit $rc); last lines of $launch_log:"
  tail -25 "$launch_log"
fi
if $gui && [ "${HOLD:-0}" = "1" ]; then
  echo "demo: HOLD=1, RViz stays up; Ctrl-C to quit"
  wait "$launch_pid" || true
fi
exit $rc
