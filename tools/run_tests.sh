#!/usr/bin/env bash
# Runs every test of am_planner: the ROS-free-core, layer and size checks, the deps.sh test, all gtests, all rostests
# (which include the off-screen RViz tests), and the benchmark framework test
# (tools/bench/test_bench.py). Prints 'N passed, N failed' last; exits 1 on any failure.
set -o pipefail
source "$(dirname "$0")/env.sh"  # repo, WS, PYENV_VERSION, ROS_HOME, ROS_LOG_DIR
JOBS="${JOBS:-2}"
results="$WS/build/test_results"
rm -rf "$results"
mkdir -p "$results/checks"

bash "$repo/tools/check_core_is_ros_free.sh" "$results/checks/core_is_ros_free.xml"
# The folders include each other one way only (the order is in tools/check_layers.py).
/usr/bin/python3 "$repo/tools/check_layers.py" "$results/checks/layers.xml" || true
# No C++ file over 600 lines, no function over 80 (tools/check_sizes.py).
/usr/bin/python3 "$repo/tools/check_sizes.py" "$results/checks/sizes.xml" || true
# `make deps` on Ubuntu 20.04 + Noetic and Debian 12, against stub apt-get/rosdep/sudo/dpkg-query.
if /usr/bin/python3 "$repo/tools/test_deps.py" "$results/checks/deps_sh.xml" > "$WS/test_deps.log" 2>&1; then
  tail -1 "$WS/test_deps.log"
else
  tail -30 "$WS/test_deps.log"
fi

cd "$WS" || exit 1
source devel/setup.bash
# Build the test executables, then run them; run_tests exits 0 even on failures, so the
# verdict comes from the result XML alone.
catkin_make -j"$JOBS" tests > "$WS/tests_build.log" 2>&1 || { tail -50 "$WS/tests_build.log"; echo "0 passed, 1 failed"; exit 1; }
catkin_make -j"$JOBS" run_tests 2>&1 | grep -E '^\[ROSTEST\]|^\[ RUN|^\[  (FAILED|PASSED)|FAILURE|Error|^-- run_tests|SUMMARY|^ \* RESULT' || true
# The benchmark framework: renderer + shape properties of short am_bench_planner runs (no timing).
echo "[BENCH] tools/bench/test_bench.py"
/usr/bin/python3 "$repo/tools/bench/test_bench.py" --ws "$WS" --xml "$results/bench/test_bench.xml" > "$WS/test_bench.log" 2>&1 \
  || tail -30 "$WS/test_bench.log"
python3 "$repo/tools/summarize_tests.py" "$results"
