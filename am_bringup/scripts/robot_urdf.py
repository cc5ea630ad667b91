#!/usr/bin/python3
"""Prints the URDF of the aerial manipulator, made from config/robot.yaml:

    <param name="robot_description" command="rosrun am_bringup robot_urdf.py ROBOT.yaml PLANNING.yaml"/>

Generated rather than written by hand so that the URDF can never drift from the robot model
the planner, the bridge and the simulator use: every dimension and limit below comes from
robot.yaml, and the joint velocity limits from planning.yaml's limits/joint_rate_max.
xacro would do the same job but is not packaged by Debian; this needs only python3-yaml.

Tree (frames as in config/simulator.yaml; both arm joints rotate about body +y, angles from
body +x towards body -z, so theta1 = pi/2 hangs straight down):

    base_link                         body (FLU, at the centre of mass)
      rotor_arm_<i>, rotor_<i>        one arm per body_vertices entry, its rotor at the vertex
      shoulder_mount                  fixed, shoulder_offset below base_link
        shoulder_link   (joint1)      revolute, joint_min[0]..joint_max[0]; link 1 along its +x
          elbow_link    (joint2)      revolute at link1_length, joint_min[1]..joint_max[1]
            end_effector              fixed at link2_length; its +x is the approach direction
      camera_link, lidar_link         fixed, with --sensor SENSOR.yaml: the sensors' mounts

Sizes that robot.yaml does not give (body plate, tube radii, rotor discs) only shape the
visuals. No inertias: nothing here simulates dynamics (the simulator nodelet does, from
robot.yaml's masses). Exit 2 on a bad file, naming the key."""
import argparse
import math
import sys

import yaml

JOINT_NAMES = ("joint1", "joint2")  # as the servos name them (config/*.yaml joint_names)
TUBE = 0.012        # m, radius of rotor arms and arm links (visual)
ROTOR_RADIUS = 0.12  # m, rotor disc (visual; ~9.5 inch propeller)
BODY = (0.18, 0.18, 0.06)  # m, body plate (visual)


class ConfigError(Exception):
    pass


def _number(node, key, where, positive=False):
    if key not in node:
        raise ConfigError(f"{where}: missing key '{key}'")
    v = node[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ConfigError(f"{where}: '{key}' must be a number, got {v!r}")
    if positive and v <= 0:
        raise ConfigError(f"{where}: '{key}' must be > 0, got {v!r}")
    return float(v)


def _vector(value, n, key, where):
    if not isinstance(value, list) or len(value) != n or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in value):
        raise ConfigError(f"{where}: '{key}' must be a list of {n} numbers, got {value!r}")
    return [float(x) for x in value]


def load_robot(path):
    with open(path) as f:
        node = yaml.safe_load(f)
    if not isinstance(node, dict):
        raise ConfigError(f"{path}: not a mapping")
    robot = {k: _number(node, k, path, positive=True) for k in ("shoulder_offset", "link1_length", "link2_length")}
    verts = node.get("body_vertices")
    if not isinstance(verts, list) or not verts:
        raise ConfigError(f"{path}: 'body_vertices' must be a non-empty list of [x, y, z], got {verts!r}")
    robot["body_vertices"] = [_vector(v, 3, f"body_vertices[{i}]", path) for i, v in enumerate(verts)]
    for k in ("joint_min", "joint_max"):
        if k not in node:
            raise ConfigError(f"{path}: missing key '{k}'")
        robot[k] = _vector(node[k], 2, k, path)
    for j in range(2):
        if not robot["joint_min"][j] < robot["joint_max"][j]:
            raise ConfigError(f"{path}: joint_min[{j}] = {robot['joint_min'][j]} is not below joint_max[{j}] = "
                              f"{robot['joint_max'][j]}")
    return robot


def load_joint_rates(path):
    with open(path) as f:
        node = yaml.safe_load(f) or {}
    limits = node.get("limits") if isinstance(node, dict) else None
    if not isinstance(limits, dict) or "joint_rate_max" not in limits:
        raise ConfigError(f"{path}: missing key 'limits/joint_rate_max'")
    rates = _vector(limits["joint_rate_max"], 2, "limits/joint_rate_max", path)
    if min(rates) <= 0:
        raise ConfigError(f"{path}: 'limits/joint_rate_max' must be > 0, got {rates}")
    return rates


def f(x):
    """Shortest text that reads back as the same double."""
    return repr(float(x))


def xyz(v):
    return " ".join(f(c) for c in v)


def tube(p, q, radius, material):
    """A cylinder visual from point p to point q (the cylinder's axis is its own z)."""
    d = [b - a for a, b in zip(p, q)]
    length = math.sqrt(sum(c * c for c in d))
    pitch = math.atan2(math.hypot(d[0], d[1]), d[2])
    yaw = math.atan2(d[1], d[0])
    mid = [(a + b) / 2 for a, b in zip(p, q)]
    return (f'    <visual>\n      <origin xyz="{xyz(mid)}" rpy="0 {f(pitch)} {f(yaw)}"/>\n'
            f'      <geometry><cylinder radius="{f(radius)}" length="{f(length)}"/></geometry>\n'
            f'      <material name="{material}"/>\n    </visual>\n')


def link(name, visuals=""):
    return f'  <link name="{name}">\n{visuals}  </link>\n' if visuals else f'  <link name="{name}"/>\n'


def fixed(name, parent, child, origin, rpy=(0.0, 0.0, 0.0)):
    return (f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{xyz(origin)}" rpy="{xyz(rpy)}"/>\n  </joint>\n')


def load_sensor_mounts(path):
    """[(frame, xyz, rpy)] of the camera and lidar sections of config/sensor.yaml."""
    with open(path) as f:
        node = yaml.safe_load(f)
    if not isinstance(node, dict):
        raise ConfigError(f"{path}: not a mapping")
    mounts = []
    for model in ("camera", "lidar"):
        where = f"{path}: {model}"
        section = node.get(model)
        if not isinstance(section, dict):
            raise ConfigError(f"{where}: missing section")
        frame = section.get("frame")
        if not isinstance(frame, str) or not frame:
            raise ConfigError(f"{where}: 'frame' must be a frame name, got {frame!r}")
        mount = section.get("mount")
        if not isinstance(mount, dict):
            raise ConfigError(f"{where}: missing 'mount' {{xyz, rpy}}")
        mounts.append((frame, _vector(mount.get("xyz"), 3, "mount/xyz", where), _vector(mount.get("rpy"), 3, "mount/rpy", where)))
    return mounts


def revolute(name, parent, child, origin, lower, upper, velocity):
    return (f'  <joint name="{name}" type="revolute">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f'    <origin xyz="{xyz(origin)}" rpy="0 0 0"/>\n    <axis xyz="0 1 0"/>\n'
            f'    <!-- effort is not modelled -->\n'
            f'    <limit lower="{f(lower)}" upper="{f(upper)}" velocity="{f(velocity)}" effort="0"/>\n  </joint>\n')


def urdf(robot, joint_rates, source, sensor_mounts=()):
    d0, d1, d2 = robot["shoulder_offset"], robot["link1_length"], robot["link2_length"]
    o = [0.0, 0.0, 0.0]
    out = ['<?xml version="1.0"?>\n',
           f'<!-- Generated by am_bringup/scripts/robot_urdf.py from {source}: do not edit. -->\n',
           '<robot name="aerial_manipulator">\n',
           '  <material name="am_body"><color rgba="0.22 0.22 0.25 1"/></material>\n',
           '  <material name="am_frame"><color rgba="0.35 0.35 0.38 1"/></material>\n',
           '  <material name="am_rotor"><color rgba="0.1 0.1 0.1 0.5"/></material>\n',
           '  <material name="am_arm"><color rgba="0.55 0.55 0.6 1"/></material>\n',
           '  <material name="am_tool"><color rgba="0.2 0.2 0.2 1"/></material>\n']
    out.append(link("base_link", f'    <visual>\n      <geometry><box size="{xyz(BODY)}"/></geometry>\n'
                                 f'      <material name="am_body"/>\n    </visual>\n'))
    for i, v in enumerate(robot["body_vertices"]):
        out.append(link(f"rotor_arm_{i}", tube(o, v, TUBE, "am_frame")))
        out.append(fixed(f"rotor_arm_{i}_joint", "base_link", f"rotor_arm_{i}", o))
        out.append(link(f"rotor_{i}", f'    <visual>\n      <geometry><cylinder radius="{f(ROTOR_RADIUS)}" '
                                      f'length="0.01"/></geometry>\n      <material name="am_rotor"/>\n    </visual>\n'))
        out.append(fixed(f"rotor_{i}_joint", "base_link", f"rotor_{i}", v))
    out.append(link("shoulder_mount", tube([0, 0, d0], o, TUBE, "am_frame")
                    + '    <visual>\n      <geometry><box size="0.05 0.05 0.04"/></geometry>\n'
                      '      <material name="am_body"/>\n    </visual>\n'))
    out.append(fixed("shoulder_mount_joint", "base_link", "shoulder_mount", [0.0, 0.0, -d0]))
    out.append(link("shoulder_link", tube(o, [d1, 0, 0], TUBE, "am_arm")))
    out.append(revolute(JOINT_NAMES[0], "shoulder_mount", "shoulder_link", o,
                        robot["joint_min"][0], robot["joint_max"][0], joint_rates[0]))
    out.append(link("elbow_link", tube(o, [d2, 0, 0], TUBE, "am_arm")))
    out.append(revolute(JOINT_NAMES[1], "shoulder_link", "elbow_link", [d1, 0.0, 0.0],
                        robot["joint_min"][1], robot["joint_max"][1], joint_rates[1]))
    out.append(link("end_effector", '    <visual>\n      <geometry><sphere radius="0.015"/></geometry>\n'
                                    '      <material name="am_tool"/>\n    </visual>\n'))
    out.append(fixed("end_effector_joint", "elbow_link", "end_effector", [d2, 0.0, 0.0]))
    for frame, origin, rpy in sensor_mounts:  # the simulated (or real) sensors' mounts
        out.append(link(frame, '    <visual>\n      <geometry><box size="0.025 0.09 0.025"/></geometry>\n'
                               '      <material name="am_tool"/>\n    </visual>\n'))
        out.append(fixed(f"{frame}_joint", "base_link", frame, origin, rpy))
    out.append("</robot>\n")
    return "".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description="URDF of the aerial manipulator from robot.yaml")
    ap.add_argument("robot_yaml")
    ap.add_argument("planning_yaml", help="planning.yaml: joint velocity limits from limits/joint_rate_max")
    ap.add_argument("--sensor", metavar="SENSOR_YAML", help="sensor.yaml: the camera and lidar mounts (fixed joints)")
    args = ap.parse_args(argv)
    try:
        robot = load_robot(args.robot_yaml)
        rates = load_joint_rates(args.planning_yaml)
        mounts = load_sensor_mounts(args.sensor) if args.sensor else ()
    except (OSError, ConfigError, yaml.YAMLError) as e:
        sys.stderr.write(f"robot_urdf.py: {e}\n")
        return 2
    sys.stdout.write(urdf(robot, rates, args.robot_yaml, mounts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
