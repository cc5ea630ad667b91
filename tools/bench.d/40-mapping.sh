#!/usr/bin/env bash
# Stage mapping: am_bench_mapping's figures (corridor time on the S1 and S2 maps, geb079 routes
# between random free points with exact and guided JPS at 0.40 / 0.60 m, distance
# queries, 20,000-point cloud insertion), medians of 21 repeats, one row per printed line.
# and the real building map shipped in the repository (am_mapping/test/data/geb079.bt; set
# GEB079='' to skip it).
source "$(dirname "$0")/stage_lib.sh"
"$WS/devel/lib/am_mapping/am_bench_mapping" --config-dir "$repo/config" --repeat 21 --geb079 "${GEB079-$repo/am_mapping/test/data/geb079.bt}" > "$BENCH_DATA/mapping.txt"
/usr/bin/python3 -c 'import json, sys; json.dump([{"output": l.rstrip()} for l in open(sys.argv[1]) if l.strip()], open(sys.argv[2], "w"), indent=1)' \
  "$BENCH_DATA/mapping.txt" "$BENCH_OUT/mapping.json"
progress mapping
