#!/usr/bin/env bash
# Stage replan: 36 in-flight replans (6 states along the S2-A plan x 6 goals moved by 0.15 m)
# through the planner core, against config/planning.yaml's replan_lead_time.
source "$(dirname "$0")/stage_lib.sh"
lead=$(/usr/bin/python3 -c 'import sys, yaml; print(float(yaml.safe_load(open(sys.argv[1]))["replan_lead_time"]))' "$repo/config/planning.yaml")
"$BENCH_PLANNER" --suite replan --lead-time "$lead" > "$BENCH_OUT/replan.json"
progress replan
