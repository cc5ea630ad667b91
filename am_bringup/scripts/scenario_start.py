#!/usr/bin/python3
"""Prints a scenario's start state (or one field of it) as YAML, for the simulator's
`initial/...` parameters:

    <param name="initial/position" type="yaml" command="rosrun am_bringup scenario_start.py FILE position"/>

so the simulated robot starts exactly where the scenario (and thus the planner) says.
Output: {position: [x, y, z], yaw: psi, joints: [theta1 .. thetaN]}, or the one field asked
for (position | yaw | joints). Exit 2 on a bad file or field."""
import sys

import yaml


def main():
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] not in ("position", "yaw", "joints")):
        sys.stderr.write("usage: scenario_start.py SCENARIO.yaml [position|yaw|joints]\n")
        return 2
    try:
        with open(sys.argv[1]) as f:
            start = (yaml.safe_load(f) or {})["start"]
        out = {"position": [float(v) for v in start["position"]],
               "yaw": float(start.get("yaw", 0.0)),
               "joints": [float(v) for v in start["joints"]]}
        if len(out["position"]) != 3 or not 1 <= len(out["joints"]) <= 8:
            raise ValueError("start.position needs 3 numbers and start.joints one per joint of the arm (1 to 8)")
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as e:
        sys.stderr.write(f"scenario_start.py: {sys.argv[1]}: bad or missing start state: {e}\n")
        return 2
    value = out[sys.argv[2]] if len(sys.argv) == 3 else out
    print(yaml.safe_dump(value, default_flow_style=True).strip().replace("\n...", ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
