#!/usr/bin/env bash
# `make sanitize`: the ROS-free cores and readers under the sanitizers, in workspaces of their
# own (never the Release one):
#  1. $SAN_WS (default <repo>/.ws_asan): -fsanitize=address,undefined (UB aborts), every gtest
#     of am_mapping and am_planning (catkin's run_tests_<pkg>_gtest), then the seeded fuzz
#     harness of the scenario, robot, map spec and .bt readers (am_fuzz_readers, FUZZ_INPUTS
#     per reader, default 10000, seed FUZZ_SEED, default 1);
#  2. $TSAN_WS (default <repo>/.ws_tsan): -fsanitize=thread, the concurrency gtests (SharedMap
#     readers and writers, concurrent plan() calls on one map).
# Prints 'sanitize: N passed, N failed' last; exits 1 on any failure or sanitizer report.
set -o pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
export PYENV_VERSION=system
JOBS="${JOBS:-2}"
SAN_WS="${SAN_WS:-$repo/.ws_asan}"
TSAN_WS="${TSAN_WS:-$repo/.ws_tsan}"
FUZZ_INPUTS="${FUZZ_INPUTS:-10000}"
FUZZ_SEED="${FUZZ_SEED:-1}"
fail=0
start=$(date +%s)

build() {  # build <ws> <flags> <targets...>
  local ws="$1" flags="$2"
  shift 2
  WS="$ws" BUILD_TYPE=RelWithDebInfo JOBS="$JOBS" bash "$repo/tools/build.sh" \
    -DCMAKE_CXX_FLAGS="$flags -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
    -DCMAKE_SHARED_LINKER_FLAGS="$flags" "$@" > "$ws/sanitize_build.log" 2>&1 ||
    { tail -30 "$ws/sanitize_build.log"; echo "sanitize: build of $ws failed"; return 1; }
}

# ---- 1. AddressSanitizer + UndefinedBehaviorSanitizer ----
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p "$SAN_WS"
if build "$SAN_WS" "-fsanitize=address,undefined -fno-sanitize-recover=undefined" &&
   (cd "$SAN_WS" && source devel/setup.bash && export ROS_HOME="$SAN_WS/ros_home" &&
    catkin_make -j"$JOBS" tests > "$SAN_WS/tests_build.log" 2>&1); then
  results="$SAN_WS/build/test_results"
  rm -rf "$results"
  (cd "$SAN_WS" && source devel/setup.bash && export ROS_HOME="$SAN_WS/ros_home" &&
   catkin_make -j1 run_tests_am_mapping_gtest run_tests_am_planning_gtest > "$SAN_WS/run_tests.log" 2>&1)
  grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$SAN_WS/run_tests.log" | head -20
  python3 "$repo/tools/summarize_tests.py" "$results" | tee "$SAN_WS/gtest_summary.txt" | tail -12 || fail=1
  if grep -qE "ERROR: (Address|Leak)Sanitizer|runtime error:" "$SAN_WS/run_tests.log"; then
    echo "sanitize: sanitizer reports in the gtests (see $SAN_WS/run_tests.log)"
    fail=1
  fi
  mkdir -p "$SAN_WS/fuzz"
  echo "fuzzing the readers: $FUZZ_INPUTS inputs each, seed $FUZZ_SEED"
  "$SAN_WS/devel/lib/am_planning/am_fuzz_readers" --inputs "$FUZZ_INPUTS" --seed "$FUZZ_SEED" \
    --config-dir "$repo/config" --work-dir "$SAN_WS/fuzz" 2> "$SAN_WS/fuzz/stderr.log" | tee "$SAN_WS/fuzz/result.json" ||
    { tail -30 "$SAN_WS/fuzz/stderr.log"; echo "sanitize: fuzz findings"; fail=1; }
else
  fail=1
fi

# ---- 2. ThreadSanitizer: the concurrency tests ----
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
mkdir -p "$TSAN_WS"
tsan_tests="am_mapping_shared_map_test am_planning_planner_test"
# shellcheck disable=SC2086  # the test targets only, not the whole workspace
if build "$TSAN_WS" "-fsanitize=thread" $tsan_tests; then
  (cd "$repo/am_mapping/test" && "$TSAN_WS/devel/lib/am_mapping/am_mapping_shared_map_test") > "$TSAN_WS/tsan.log" 2>&1 || fail=1
  (cd "$repo/am_planning/test" && "$TSAN_WS/devel/lib/am_planning/am_planning_planner_test" \
     --gtest_filter='Planner.Concurrent*') >> "$TSAN_WS/tsan.log" 2>&1 || fail=1
  grep -E "WARNING: ThreadSanitizer|PASSED|FAILED" "$TSAN_WS/tsan.log"
  if grep -q "WARNING: ThreadSanitizer" "$TSAN_WS/tsan.log"; then fail=1; fi
else
  fail=1
fi

echo "sanitize: $(( $(date +%s) - start )) s"
if [ "$fail" = 0 ]; then echo "sanitize: ok"; else echo "sanitize: FAILED"; fi
exit "$fail"
