#!/usr/bin/python3
"""Rostest (issue 10, section 4): bad input on every ROS interface of the headless stack.
Each bad goal gets a PlanResult INVALID_REQUEST with the reason, each bad trajectory a refusal
with the reason on /bridge/status, each bad cloud, odometry or joint state a warning on
/rosout; nothing crashes or blocks (the bridge keeps streaming, the robot keeps hovering), and
a valid goal sent after all of them still succeeds and is flown."""
import math
import os
import struct
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import CoupledTrajectory, EeGoal, PlanResult
from am_msgs.srv import PlanToEePose
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState, PointCloud2, PointField
from std_msgs.msg import String

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402

NAN, INF = float("nan"), float("inf")


def pose_goal(x, y, z, qx=0.0, qy=0.0, qz=0.0, qw=1.0, frame="map"):
    m = PoseStamped()
    m.header.frame_id = frame
    m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, z
    o = m.pose.orientation
    o.x, o.y, o.z, o.w = qx, qy, qz, qw
    return m


def full_goal(pos, mode=EeGoal.DIRECTION_NONE, direction=(1, 0, 0), dmin=(0, 0, 0), dmax=(0, 0, 0),
              envelope=EeGoal.ENVELOPE_POLYHEDRON, frame="map"):
    m = EeGoal()
    m.header.frame_id = frame
    m.position.x, m.position.y, m.position.z = pos
    m.direction_mode = mode
    m.direction.x, m.direction.y, m.direction.z = direction
    m.direction_min.x, m.direction_min.y, m.direction_min.z = dmin
    m.direction_max.x, m.direction_max.y, m.direction_max.z = dmax
    m.envelope = envelope
    return m


def cloud(points, point_step=12, frame="map", width=None, data=None):
    """An x/y/z float32 cloud of `points`; point_step / width / data override the layout."""
    m = PointCloud2()
    m.header.frame_id = frame
    m.header.stamp = rospy.Time.now()  # the mapping nodelet refuses clouds older than max_cloud_age
    m.height = 1
    m.width = len(points) if width is None else width
    m.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
    m.point_step = point_step
    m.row_step = m.point_step * m.width
    m.data = data if data is not None else b"".join(struct.pack("<3f", *p) for p in points)
    return m


def trajectory(plan_id, durations=(4.0,), degrees=(5, 3, 3), frame="map", names=("joint1", "joint2"), counts=None):
    """A trajectory holding the S1 start (coefficient counts from the degrees unless `counts`)."""
    m = CoupledTrajectory()
    m.header.frame_id = frame
    m.header.stamp = rospy.Time.now() + rospy.Duration(0.3)
    m.plan_id = plan_id
    m.durations = list(durations)
    m.position_degree, m.yaw_degree, m.joint_degree = degrees
    m.joint_names = list(names)
    n = len(durations)
    pc, yc, jc = counts or (n * 3 * (degrees[0] + 1), n * (degrees[1] + 1), n * 2 * (degrees[2] + 1))
    m.position_coeffs = [0.0] * pc
    m.yaw_coeffs = [0.0] * yc
    m.joint_coeffs = [0.0] * jc
    for i in range(min(n, pc // (3 * (degrees[0] + 1)))):
        for d, v in enumerate((-1.0, 0.0, 0.6)):
            m.position_coeffs[(i * 3 + d) * (degrees[0] + 1)] = v
    return m


class BadInputTest(unittest.TestCase):
    def test_bad_input_everywhere_then_a_valid_goal(self):
        rospy.init_node("bad_input_test")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        lock = threading.Lock()
        results, statuses, logs = [], [], []

        def keep(store):
            def cb(m):
                with lock:
                    store.append(m)
            return cb

        rospy.Subscriber("/planning/result", PlanResult, keep(results), queue_size=100)
        rospy.Subscriber("/bridge/status", String, keep(statuses), queue_size=100)
        rospy.Subscriber("/rosout", Log, keep(logs), queue_size=1000)
        robot = sg.ros_robot("/planning/robot")
        watcher = sg.RobotWatcher(robot, rospy.get_param("/planning/joint_names"),
                                  "/mavros/local_position/odom", "/dynamixel_workbench/joint_states")
        goal_pub = rospy.Publisher("/planning/ee_goal", PoseStamped, queue_size=20)
        full_pub = rospy.Publisher("/planning/ee_goal_full", EeGoal, queue_size=20)
        cloud_pub = rospy.Publisher("/mapping/cloud_in", PointCloud2, queue_size=10)
        odom_pub = rospy.Publisher("/mavros/local_position/odom", Odometry, queue_size=10)
        joints_pub = rospy.Publisher("/dynamixel_workbench/joint_states", JointState, queue_size=10)
        traj_pub = rospy.Publisher("/planning/trajectory", CoupledTrajectory, queue_size=20)
        pubs = [goal_pub, full_pub, cloud_pub, odom_pub, joints_pub, traj_pub]

        def status():
            with lock:
                return statuses[-1].data if statuses else ""

        self.assertTrue(sg.wait_for(lambda: watcher.ready() and status().startswith("hold: no trajectory yet") and
                                    all(p.get_num_connections() > 0 for p in pubs), 60.0),
                        f"stack not up: status '{status()}'")
        hover = list(watcher.position)
        table = []  # (interface, input, answer) for the log

        # ---- goals: each answered by one INVALID_REQUEST result naming the problem ----
        def expect_result(pub, msg, part, what):
            with lock:
                n = len(results)
            pub.publish(msg)
            self.assertTrue(sg.wait_for(lambda: len(results) > n, 10.0), f"{what}: no result")
            with lock:
                r = results[n]
            self.assertEqual(r.status, PlanResult.INVALID_REQUEST, f"{what}: {r.status} {r.reason}")
            self.assertIn(part, r.reason, what)
            table.append((pub.name, what, r.reason))

        expect_result(goal_pub, pose_goal(NAN, 0.0, 1.0), "not finite", "NaN position")
        expect_result(goal_pub, pose_goal(1.0, INF, 1.0), "not finite", "inf position")
        expect_result(goal_pub, pose_goal(1.0, 0.0, 1.0, qw=0.0), "zero quaternion", "zero quaternion")
        expect_result(goal_pub, pose_goal(1.0, 0.0, 1.0, qw=2.0), "norm 2", "unnormalised quaternion")
        expect_result(goal_pub, pose_goal(1.0, 0.0, 1.0, qw=NAN), "not finite", "NaN quaternion")
        expect_result(goal_pub, pose_goal(1.0, 0.0, 1.0, frame="nowhere"), "cannot transform", "unknown frame")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), EeGoal.DIRECTION_FIXED, direction=(NAN, 0, 0)),
                      "zero or not finite", "NaN direction")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), EeGoal.DIRECTION_FIXED, direction=(0, 0, 0)),
                      "zero or not finite", "zero direction")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), EeGoal.DIRECTION_RANGE, dmin=(0.5, 0, 0), dmax=(0.1, 1, 1)),
                      "min > max", "direction range min > max")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), EeGoal.DIRECTION_RANGE, dmin=(0, INF, 0), dmax=(1, 1, 1)),
                      "not finite", "inf in a direction range")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), mode=7), "direction_mode 7", "unknown direction mode")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), envelope=9), "envelope 9", "unknown envelope")
        expect_result(full_pub, full_goal((NAN, 0.0, 1.0)), "not finite", "NaN goal position (EeGoal)")
        expect_result(full_pub, full_goal((1.0, 0.0, 1.0), frame="nowhere"), "cannot transform", "unknown frame")
        call = rospy.ServiceProxy("/planning/plan_to_ee_pose", PlanToEePose)
        res = call(goal=full_goal((NAN, 0.0, 1.0)), execute=True)
        self.assertEqual(res.result.status, PlanResult.INVALID_REQUEST)
        table.append(("/planning/plan_to_ee_pose", "NaN goal position", res.result.reason))

        # ---- trajectories: each refused whole by the bridge, the reason on ~status ----
        def expect_refused(msg, part, what):
            traj_pub.publish(msg)
            tag = f"plan {msg.plan_id} refused"
            self.assertTrue(sg.wait_for(lambda: tag in status(), 5.0), f"{what}: {status()}")
            self.assertIn(part, status(), what)
            table.append(("/planning/trajectory", what, status()))

        expect_refused(trajectory(901, durations=()), "no segments", "empty durations")
        expect_refused(trajectory(902, counts=(17, 4, 8)), "position_coeffs has 17 values", "coefficient count")
        expect_refused(trajectory(903, degrees=(0, 0, 0)), "degree 0", "degree 0")
        expect_refused(trajectory(904, durations=(INF,)), "durations[0]", "infinite duration")
        expect_refused(trajectory(905, durations=(-1.0,)), "durations[0]", "negative duration")
        expect_refused(trajectory(906, names=("joint1",)), "joint names", "one joint name")
        expect_refused(trajectory(907, frame="odom"), "frame 'odom'", "wrong frame")
        expect_refused(trajectory(908, durations=[0.01] * 10000, counts=(0, 0, 0)), "more than max_segments",
                       "10,000 segments")

        # ---- clouds, odometry, joint states: dropped or skipped with a warning ----
        def expect_warning(pub, msg, part, what):
            pub.publish(msg)
            self.assertTrue(sg.wait_for(lambda: any(part in m.msg for m in logs), 10.0), f"{what}: no warning '{part}'")
            with lock:
                text = next(m.msg for m in logs if part in m.msg)
            table.append((pub.name, what, text))

        expect_warning(cloud_pub, cloud([(NAN, 0, 1), (1, INF, 1), (0, 0, -INF)]), "all 3 points invalid",
                       "NaN/inf points")
        big = 1000001  # one more than max_cloud_points (mapping.yaml)
        expect_warning(cloud_pub, cloud([], width=big, data=bytes(12 * big)), "more than max_cloud_points",
                       "10^6 + 1 points")
        expect_warning(cloud_pub, cloud([(0.0, 0.0, 1.0)] * 4, point_step=8), "does not fit in point_step",
                       "point_step too small")
        expect_warning(cloud_pub, cloud([(0.0, 0.0, 1.0)] * 4, width=40), "does not hold", "data too short")
        stale = cloud([(0.0, 0.0, 1.0)])
        stale.header.stamp -= rospy.Duration(5.0)
        expect_warning(cloud_pub, stale, "in the past", "stamped 5 s ago")
        expect_warning(cloud_pub, cloud([(0.0, 0.0, 1.0)], frame="nowhere"), "no transform nowhere", "unknown frame")
        bad_odom = Odometry()
        bad_odom.header.frame_id = "map"
        bad_odom.pose.pose.position.x = NAN
        bad_odom.pose.pose.orientation.w = 1.0
        expect_warning(odom_pub, bad_odom, "odometry is not finite", "NaN odometry (planning)")
        expect_warning(odom_pub, bad_odom, "odometry with a non-finite", "NaN odometry (bridge)")
        js = JointState(name=["joint1"], position=[0.6])
        expect_warning(joints_pub, js, "joint 'joint2' is not in the joint state", "missing joint name (planning)")
        expect_warning(joints_pub, js, "joint state without positions", "missing joint name (bridge)")
        js = JointState(name=["joint1", "joint2"], position=[0.6])  # lengths differ: same answers (throttled)
        joints_pub.publish(js)
        table.append((joints_pub.name, "names and positions of different lengths", "ignored (as above, throttled)"))
        js = JointState(name=["joint1", "joint2"], position=[NAN, -0.9])
        expect_warning(joints_pub, js, "joint state is not finite", "NaN joint position (planning)")
        expect_warning(joints_pub, js, "joint state with non-finite positions", "NaN joint position (bridge)")

        # ---- nothing crashed, nothing blocked: the stack still streams and hovers ----
        with lock:
            n_status = len(statuses)
        self.assertTrue(sg.wait_for(lambda: len(statuses) >= n_status + 2, 5.0), "the bridge stopped reporting")
        self.assertTrue(status().startswith("hold:"), status())
        self.assertLess(sg.norm(sg.sub(watcher.position, hover)), 0.03, "the robot moved")
        self.assertTrue(all(math.isfinite(v) for v in watcher.position))

        # ---- and a valid goal still succeeds and is flown ----
        goal = sg.goal_message(sc, "polyhedron")
        res = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)
        pid = res.trajectory.plan_id
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"tracking plan {pid}"), 5.0), status())
        T = res.result.stats.arrival_time_s
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"hold: trajectory of plan {pid} finished"), T + 10.0),
                        status())
        gp = [goal.position.x, goal.position.y, goal.position.z]
        self.assertTrue(sg.wait_for(lambda: sg.norm(sg.sub(watcher.end_effector()[0], gp)) < 0.05, 5.0))
        for interface, what, answer in table:
            rospy.loginfo("bad input | %s | %s | %s", interface, what, answer)
            print(f"| {interface} | {what} | {answer} |")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "bad_input", BadInputTest)
