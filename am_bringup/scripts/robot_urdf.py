#!/usr/bin/python3
"""Prints a robot's URDF with the onboard sensors' mounts added:

    <param name="robot_description" command="rosrun am_bringup robot_urdf.py ROBOT.urdf --sensor SENSOR.yaml"/>

ROBOT.urdf is the robot as it is (config/robot.urdf for the shipped aerial manipulator, or a
lab's own URDF); --sensor adds, from config/sensor.yaml, one fixed joint base_link -> <frame>
per sensor section (camera, lidar) with its mount pose, so TF knows where the simulated (or
real) sensor sits and the mapping nodelet can place its clouds. A frame the URDF already has is
left as it is (a lab's URDF may carry its real mount). Exit 2 on a bad file, naming the key."""
import argparse
import sys
import xml.etree.ElementTree as ET

import yaml


class ConfigError(Exception):
    pass


def _vector(value, n, key, where):
    if not isinstance(value, list) or len(value) != n or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
        raise ConfigError(f"{where}: '{key}' must be a list of {n} numbers, got {value!r}")
    return [float(x) for x in value]


def xyz(v):
    return " ".join(repr(float(c)) for c in v)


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


def with_mounts(urdf_text, mounts, where):
    """The URDF text with a link and a fixed joint from base_link per mount, before </robot>."""
    try:
        links = {l.get("name") for l in ET.fromstring(urdf_text).findall("link")}
    except ET.ParseError as e:
        raise ConfigError(f"{where}: not a URDF ({e})")
    if "base_link" not in links:
        raise ConfigError(f"{where}: no link 'base_link' to mount the sensors on")
    add = []
    for frame, origin, rpy in mounts:
        if frame in links:
            continue
        add.append(f'  <link name="{frame}">\n    <visual>\n      <geometry><box size="0.025 0.09 0.025"/></geometry>\n'
                   f'      <material name="{frame}_material"><color rgba="0.2 0.2 0.2 1"/></material>\n    </visual>\n  </link>\n'
                   f'  <joint name="{frame}_joint" type="fixed">\n    <parent link="base_link"/>\n    <child link="{frame}"/>\n'
                   f'    <origin xyz="{xyz(origin)}" rpy="{xyz(rpy)}"/>\n  </joint>\n')
    end = urdf_text.rfind("</robot>")
    if end < 0:
        raise ConfigError(f"{where}: no </robot>")
    return urdf_text[:end] + "".join(add) + urdf_text[end:]


def main(argv=None):
    ap = argparse.ArgumentParser(description="a URDF with the sensor mounts of sensor.yaml added")
    ap.add_argument("robot_urdf")
    ap.add_argument("--sensor", metavar="SENSOR_YAML", help="sensor.yaml: the camera and lidar mounts (fixed joints)")
    args = ap.parse_args(argv)
    try:
        text = open(args.robot_urdf).read()
        mounts = load_sensor_mounts(args.sensor) if args.sensor else ()
        out = with_mounts(text, mounts, args.robot_urdf)
    except (OSError, ConfigError, yaml.YAMLError) as e:
        sys.stderr.write(f"robot_urdf.py: {e}\n")
        return 2
    sys.stdout.write(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
