#!/usr/bin/python3
"""Prints a scenario's start state as YAML, for the simulator's `initial` parameters:

    <param name="initial" type="yaml" command="rosrun am_bringup scenario_start.py FILE"/>

so the simulated robot starts exactly where the scenario (and thus the planner) says.
Output: {position: [x, y, z], yaw: psi, joints: [theta1, theta2]}. Exit 2 on a bad file."""
import sys

import yaml


def main():
    if len(sys.argv) != 2:
        sys.stderr.write("usage: scenario_start.py SCENARIO.yaml\n")
        return 2
    try:
        with open(sys.argv[1]) as f:
            start = (yaml.safe_load(f) or {})["start"]
        out = {"position": [float(v) for v in start["position"]],
               "yaw": float(start.get("yaw", 0.0)),
               "joints": [float(v) for v in start["joints"]]}
        if len(out["position"]) != 3 or len(out["joints"]) != 2:
            raise ValueError("start.position needs 3 numbers and start.joints 2")
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as e:
        sys.stderr.write(f"scenario_start.py: {sys.argv[1]}: bad or missing start state: {e}\n")
        return 2
    print(yaml.safe_dump(out, default_flow_style=True).strip())
    return 0


if __name__ == "__main__":
    sys.exit(main())
