#!/usr/bin/python3
"""Rostest (issue 18, section 2): the mapping nodelet's self-filter with config/mapping.yaml's
bodies on the URDF's frames. Points on every part of the robot (body, rotor arms, propellers,
shoulder, upper arm, forearm, end effector; each a little off the part's axis, inside the
margin) never enter the map; points in free space do. The arm pose comes from joint states
through robot_state_publisher, the body pose from a static TF; the cloud is in camera_link."""
import math
import os
import struct
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
import yaml
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState, PointCloud2, PointField
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402  (the robot model from the URDF)

BODY = {"t": (0.4, -0.3, 1.2), "ypr": (0.5, 0.1, -0.05)}  # self_filter.test's map -> base_link
JOINTS = (0.9, -0.5)


def rot(ypr):
    """Rotation matrix (rows) of yaw-pitch-roll about fixed z, y, x (tf2 static_transform_publisher)."""
    y, p, r = ypr
    cy, sy, cp, sp, cr, sr = math.cos(y), math.sin(y), math.cos(p), math.sin(p), math.cos(r), math.sin(r)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def apply(R, t, v):
    return tuple(sum(R[i][k] * v[k] for k in range(3)) + t[i] for i in range(3))


def add(a, b, s=1.0):
    return tuple(x + s * y for x, y in zip(a, b))


def robot_points(robot, body_vertices):
    """Points on the robot in base_link (FLU): each part's centre line, pushed 0.03 m sideways.
    `robot`: the URDF's arm (send_scenario_goal.Robot), shoulder and elbow its joint origins."""
    (shoulder, elbow), ee, _ = robot.arm_body(JOINTS)
    shoulder, elbow, ee = tuple(shoulder), tuple(elbow), tuple(ee)
    u1, u2 = add(elbow, shoulder, -1.0), add(ee, elbow, -1.0)  # link 1 and link 2 (full length)
    side = (0.0, 0.03, 0.0)
    pts = [(0.0, 0.0, 0.0), (0.08, -0.08, 0.05), shoulder, add(shoulder, (0.0, 0.0, 0.05))]
    for v in body_vertices:
        pts += [add(tuple(0.5 * c for c in v), side), tuple(v), add(tuple(v), (0.1, 0.1, 0.03))]  # arm, hub, prop tip
    for f in (0.25, 0.5, 0.75):
        pts += [add(add(shoulder, u1, f), side), add(add(elbow, u2, f), side)]
    pts += [ee, add(ee, (0.0, 0.0, -0.05))]
    return pts


def free_points():
    """Points in base_link well clear of every body (the arm hangs below and in front)."""
    return [(1.2, 0.0, 0.1), (0.8, 0.9, 0.2), (1.0, -0.8, -0.6), (0.3, 0.0, 1.0), (0.0, 1.1, -0.3)]


def cloud(points_base, mount):
    """camera_link cloud of base_link points (the mount's rpy is zero in sensor.yaml)."""
    m = PointCloud2()
    m.header.frame_id = "camera_link"
    m.header.stamp = rospy.Time.now()
    m.height, m.width = 1, len(points_base)
    m.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
    m.point_step, m.row_step = 12, 12 * len(points_base)
    m.data = b"".join(struct.pack("<3f", *add(p, mount, -1.0)) for p in points_base)
    return m


def wait_for(cond, timeout):
    end = rospy.Time.now() + rospy.Duration(timeout)
    while not rospy.is_shutdown() and rospy.Time.now() < end:
        if cond():
            return True
        rospy.sleep(0.02)
    return cond()


class SelfFilterTest(unittest.TestCase):
    def test_only_free_space_points_are_inserted(self):
        rospy.init_node("self_filter_test")
        robot_yaml = yaml.safe_load(open(rospy.get_param("~robot_yaml")))
        robot = sg.Robot(robot_yaml, rospy.get_param("/robot_description"))
        camera = yaml.safe_load(open(rospy.get_param("~sensor_yaml")))["camera"]
        self.assertEqual(camera["mount"]["rpy"], [0.0, 0.0, 0.0])
        mount = tuple(camera["mount"]["xyz"])
        lock = threading.Lock()
        cells, logs = [], []

        def on_cells(a):
            with lock:
                cells[:] = [(p.x, p.y, p.z) for m in a.markers for p in m.points]

        def on_log(m):
            with lock:
                logs.append(m.msg)

        rospy.Subscriber("/mapping/occupied_cells", MarkerArray, on_cells, queue_size=5)
        rospy.Subscriber("/rosout", Log, on_log, queue_size=200)
        pub = rospy.Publisher("/mapping/cloud_in", PointCloud2, queue_size=5)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0, 30.0))
        on, free = robot_points(robot, robot_yaml["body_vertices"]), free_points()

        # No joint state yet: the arm's frames are not on TF at the cloud's stamp.
        pub.publish(cloud(on + free, mount))
        part = "no transform of the self-filter frame"
        self.assertTrue(wait_for(lambda: any(part in m for m in logs), 15.0), "no warning about the arm's frames")

        joints = rospy.Publisher(rospy.get_param("~joint_state_topic"), JointState, queue_size=10)
        stop = threading.Event()

        def stream():
            while not stop.is_set() and not rospy.is_shutdown():
                joints.publish(JointState(header=rospy.Header(stamp=rospy.Time.now()), name=["joint1", "joint2"],
                                          position=list(JOINTS)))
                rospy.sleep(0.02)

        threading.Thread(target=stream, daemon=True).start()
        R, t = rot(BODY["ypr"]), BODY["t"]
        expected = [apply(R, t, p) for p in free]
        robot_map = [apply(R, t, p) for p in on]

        def send_and_check():
            """Re-sent until it lands: the first joint states may reach TF after the first cloud."""
            pub.publish(cloud(on + free, mount))
            rospy.sleep(0.2)
            with lock:
                return len(cells) >= len(free)

        self.assertTrue(wait_for(send_and_check, 20.0), "the free-space points never reached the map")
        stop.set()
        with lock:
            got = list(cells)
        rospy.loginfo("occupied cells %s; robot points (map) %s", got, robot_map)
        self.assertEqual(len(got), len(free), f"occupied cells {got}")
        for p in expected:
            self.assertTrue(any(all(abs(a - b) <= 0.05 + 1e-6 for a, b in zip(c, p)) for c in got), f"{p} missing")
        for p in robot_map:
            near = [c for c in got if math.dist(c, p) < 0.2]
            self.assertFalse(near, f"robot point {p} in the map as {near}")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "self_filter", SelfFilterTest)
