#!/usr/bin/env bash
# `make sanitize`: the sanitizer runs of issue 10 §5, each in a workspace of its own.
#  1. ASan + UBSan ($SAN_WS, default <repo>/.ws_asan): every gtest of the four packages (core
#     gtests and message tests) and the reader fuzz harness (am_fuzz_readers, >= 10,000 seeded
#     mutated scenario / robot / map-spec / .bt inputs). Any report aborts that binary.
#  2. TSan ($TSAN_WS, default <repo>/.ws_tsan): the concurrency tests: SharedMap readers and
#     writers and the corridor cache, concurrent plan() calls on one map, the two-thread
#     random-world sweep (one planner shared by both threads), and the planning nodelet's
#     worker queue (GoalQueue: producers on several threads, one worker, map revisions, stop).
#     The bridge has no state shared between threads: its subscriptions and its timer run on
#     one callback thread of its own (ros/own_callback_thread.h), so there is nothing of ours
#     for TSan to see there; the ROS libraries themselves are not TSan-instrumented here.
# Results are JUnit XML in $SAN_WS/test_results (one case per binary: pass = exit 0 and no
# sanitizer report); prints 'N passed, N failed' last and exits 1 on any failure.
set -o pipefail
source "$(dirname "$0")/env.sh"  # repo, WS, PYENV_VERSION, ROS_HOME, ROS_LOG_DIR
SAN_WS="${SAN_WS:-$repo/.ws_asan}"
TSAN_WS="${TSAN_WS:-$repo/.ws_tsan}"
FUZZ_INPUTS="${FUZZ_INPUTS:-10000}"
PARTS="${SANITIZE_PARTS:-asan tsan}"  # which runs, e.g. SANITIZE_PARTS=tsan
results="$SAN_WS/test_results"
rm -rf "$results"
mkdir -p "$results"
t0=$(date +%s)

# build WS FLAGS TARGETS...: a RelWithDebInfo workspace with the sanitizer flags.
build() {
  local ws="$1" flags="$2"
  shift 2
  echo "sanitize: building $(basename "$ws") ($flags): $*"
  WS="$ws" BUILD_TYPE=RelWithDebInfo bash "$repo/tools/build.sh" "$@" \
    "-DCMAKE_CXX_FLAGS=$flags -fno-omit-frame-pointer" \
    "-DCMAKE_EXE_LINKER_FLAGS=$flags" "-DCMAKE_SHARED_LINKER_FLAGS=$flags" > "$ws.build.log" 2>&1 \
    || { tail -30 "$ws.build.log"; return 1; }
}

# run NAME COMMAND...: one JUnit case; fails on a non-zero exit or any sanitizer report.
run() {
  local name="$1"
  shift
  local log="$results/$name.log" s
  s=$(date +%s.%N)
  "$@" > "$log" 2>&1
  local rc=$?
  local secs
  secs=$(python3 -c "import time; print(round(time.time() - $s, 2))")
  local report=""
  grep -qE "ERROR: (Address|Leak|Thread)Sanitizer|WARNING: ThreadSanitizer|runtime error:" "$log" && report=yes
  python3 - "$results/$name.xml" "$name" "$rc" "$report" "$secs" "$log" <<'EOF'
import sys
from xml.sax.saxutils import escape
out, name, rc, report, secs, log = sys.argv[1:]
ok = rc == "0" and not report
tail = open(log, errors="replace").read()[-4000:]
body = "" if ok else f'<failure message="exit {rc}{", sanitizer report" if report else ""}">{escape(tail)}</failure>'
open(out, "w").write(f'<testsuite name="sanitize" tests="1"><testcase classname="sanitize" name="{name}" time="{secs}">{body}</testcase></testsuite>\n')
EOF
  if [ "$rc" = 0 ] && [ -z "$report" ]; then echo "sanitize: $name ok (${secs} s)"; else echo "sanitize: $name FAILED (exit $rc${report:+, sanitizer report}; $log)"; fi
}

export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$repo/tools/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"

# Every gtest target (core gtests and message tests; the rostest clients need a roscore).
gtests=()
for src in "$repo"/am_*/test/core/*_test.cpp "$repo"/am_*/test/ros/*_msgtest.cpp; do
  pkg="$(basename "$(dirname "$(dirname "$(dirname "$src")")")")"
  gtests+=("${pkg}_$(basename "$src" .cpp)")
done

# ---- 1. ASan + UBSan ----
if [[ " $PARTS " != *" asan "* ]]; then :
elif build "$SAN_WS" "-fsanitize=address,undefined -fno-sanitize-recover=undefined" "${gtests[@]}" am_fuzz_readers; then
  for exe in "$SAN_WS"/devel/lib/am_*/am_*_test "$SAN_WS"/devel/lib/am_*/am_*_msgtest; do
    [ -x "$exe" ] || continue
    run "asan_$(basename "$exe")" "$exe"
  done
  run "asan_fuzz_readers" "$SAN_WS/devel/lib/am_planning/am_fuzz_readers" --config-dir "$repo/config" --inputs "$FUZZ_INPUTS" --seed 1
else
  run "asan_build" false
fi

# ---- 2. TSan: the concurrency tests ----
unset ASAN_OPTIONS LSAN_OPTIONS
if [[ " $PARTS " != *" tsan "* ]]; then :
elif build "$TSAN_WS" "-fsanitize=thread" am_mapping_shared_map_test am_mapping_corridor_builder_test \
    am_planning_planner_test am_planning_random_worlds_test am_planning_goal_queue_test; then
  run "tsan_shared_map_readers_writers" "$TSAN_WS/devel/lib/am_mapping/am_mapping_shared_map_test"
  run "tsan_shared_map_and_cache" "$TSAN_WS/devel/lib/am_mapping/am_mapping_corridor_builder_test" --gtest_filter='SharedMap.*:CorridorBuilder.CacheFollowsMapChanges'
  run "tsan_concurrent_plans" "$TSAN_WS/devel/lib/am_planning/am_planning_planner_test" --gtest_filter='Planner.ConcurrentPlansOnOneMapAgree:Planner.PlanIsConstAndRepeatable'
  run "tsan_two_thread_sweep" "$TSAN_WS/devel/lib/am_planning/am_planning_random_worlds_test" --gtest_filter='RandomWorlds.TwoThreadSweepSmall'
  run "tsan_planning_goal_queue" "$TSAN_WS/devel/lib/am_planning/am_planning_goal_queue_test"
else
  run "tsan_build" false
fi

echo "sanitize: done in $(( $(date +%s) - t0 )) s"
python3 "$repo/tools/summarize_tests.py" "$results"
