#!/usr/bin/env bash
# Stage profile (issue 20): where a plan's time goes. For S1, S2-A and a slalom of 14 walls
# (about 41 polyhedra), the polyhedron planner's median stage timings (am_bench_planner
# --suite profile, without the profiler: corridor, NLP, audit, the rest = end configuration,
# time allocation and verification) and, from `perf record` of the same runs repeated (self time per symbol, ~5 kHz), the
# share of the samples per pipeline stage (tools/bench/perf_profile.py's buckets) and the top
# symbols. Writes profile.json: {scenes: [{scene, timing, perf_samples, buckets_pct,
# top_symbols}], perf}. Without a usable perf (perf_event_paranoid, containers) the timings
# alone (perf: "unavailable: <why>"). About 1 minute.
source "$(dirname "$0")/stage_lib.sh"
rows="$BENCH_DATA/profile_rows.jsonl"
: > "$rows"
perf_note="perf record -F 4999, self time per symbol"
for scene in s1:31 s2a:31 slalom14:11; do
  name="${scene%%:*}" runs="${scene##*:}"
  timing="$BENCH_DATA/profile_$name.json" data="$BENCH_DATA/profile_$name.perf"
  # The timings from a run without the profiler (sampling slows the process); then the same
  # runs under perf for the shares.
  "$BENCH_PLANNER" --suite profile --scenario "$name" --runs "$runs" > "$timing"
  if perf record -q -F 4999 -o "$data" -- "$BENCH_PLANNER" --suite profile --scenario "$name" --runs "$runs" \
       > /dev/null 2> "$BENCH_DATA/profile_$name.perf.log"; then
    /usr/bin/python3 "$repo/tools/bench/perf_profile.py" --scene "$name" --timing "$timing" --perf-data "$data" >> "$rows"
  else
    perf_note="unavailable: $(tail -1 "$BENCH_DATA/profile_$name.perf.log")"
    /usr/bin/python3 -c 'import json,sys; print(json.dumps({"scene": sys.argv[1], "timing": json.load(open(sys.argv[2]))}))' \
      "$name" "$timing" >> "$rows"
  fi
  rm -f "$data"
done
/usr/bin/python3 - "$rows" "$perf_note" > "$BENCH_OUT/profile.json" <<'PY'
import json, sys
scenes = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
print(json.dumps({"scenes": scenes, "perf": sys.argv[2]}))
PY
progress profile
