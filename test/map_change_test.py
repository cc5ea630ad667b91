#!/usr/bin/python3
"""Rostest (issue 10, section 2): an obstacle appears across the path mid-flight. The headless
S1 stack flies the scenario goal; at a quarter of the flight a PointCloud2 of a 0.5 m box
centred on the path ahead (~obstacle_at: path = at 65 % of it, expecting a replan; goal = on
the end-effector goal, which no replan can reach: expecting a braking stop) goes to
/mapping/cloud_in. The planning nodelet's
map-change guard must report it on /planning/result (goal_id 0: SUCCESS = replanned, STOPPED =
braking to rest), and the flown hull (from odometry + joint states) must never touch that box
nor the scenario's; replanned, the end-effector reaches the goal; stopped, the robot comes to
rest before the box."""
import os
import struct
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
import tf2_ros
from am_msgs.msg import PlanResult
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import PointCloud2, PointField

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402
from stack_client import StackClient  # noqa: E402


def position_at(msg, tau):
    """Position of an am_msgs/CoupledTrajectory at tau (s), clamped to [0, T]."""
    n = msg.position_degree + 1
    tau = max(0.0, min(tau, sum(msg.durations)))
    for i, d in enumerate(msg.durations):
        if tau <= d or i == len(msg.durations) - 1:
            t = min(tau, d)
            return [sum(msg.position_coeffs[(i * 3 + k) * n + j] * t ** j for j in range(n)) for k in range(3)]
        tau -= d


class MapChangeTest(unittest.TestCase):
    def test_obstacle_across_the_path(self):
        rospy.init_node("map_change_test")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        half = 0.25
        lock = threading.Lock()
        results = []

        def on_result(m):
            with lock:
                results.append(m)

        rospy.Subscriber("/planning/result", PlanResult, on_result, queue_size=100)
        cloud_pub = rospy.Publisher("/mapping/cloud_in", PointCloud2, queue_size=2, latch=True)
        boxes = sg.scenario_boxes(sc)
        client = StackClient()
        status, watcher = client.status, client.watcher
        goal, res = client.fly_goal(self, sc)
        traj, T = res.trajectory, res.result.stats.arrival_time_s
        t0 = traj.header.stamp.to_sec()
        where = rospy.get_param("~obstacle_at", "path")
        centre = position_at(traj, 0.65 * T) if where == "path" else [goal.position.x, goal.position.y,
                                                                        goal.position.z]
        obstacle = sg.Box({"min": [c - half for c in centre], "max": [c + half for c in centre]})
        watcher.boxes = boxes + [obstacle]
        rospy.loginfo("obstacle %s +- %.2f m on the %s (T = %.2f s)", centre, half, where, T)

        # A sensor straight above the box (so its rays clear nothing else), seeing the box filled.
        sensor = TransformStamped()
        sensor.header.stamp = rospy.Time.now()
        sensor.header.frame_id = "map"
        sensor.child_frame_id = "test_sensor"
        sensor.transform.translation.x, sensor.transform.translation.y = centre[0], centre[1]
        sensor.transform.translation.z = 2.9
        sensor.transform.rotation.w = 1.0
        broadcaster = tf2_ros.StaticTransformBroadcaster()
        broadcaster.sendTransform(sensor)
        step = 0.05
        k = int(round(2 * half / step))
        pts = [(-half + step * i, -half + step * j, centre[2] - 2.9 - half + step * m)
               for i in range(k + 1) for j in range(k + 1) for m in range(k + 1)]
        cloud = PointCloud2()
        cloud.header.frame_id = "test_sensor"
        cloud.height, cloud.width = 1, len(pts)
        cloud.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
        cloud.point_step, cloud.row_step = 12, 12 * len(pts)
        cloud.data = b"".join(struct.pack("<3f", *p) for p in pts)

        self.assertTrue(sg.wait_for(lambda: rospy.Time.now().to_sec() > t0 + 0.25 * T, T))
        with lock:
            n_results = len(results)
        cloud.header.stamp = rospy.Time.now()
        cloud_pub.publish(cloud)
        # The event carries the flown goal's id (replans belong to their goal).
        self.assertTrue(sg.wait_for(lambda: any("map changed" in r.reason for r in results[n_results:]), 5.0),
                        "the map change was not reported on /planning/result")
        with lock:
            event = next(r for r in results[n_results:] if "map changed" in r.reason)
        rospy.loginfo("map change: status %d: %s", event.status, event.reason)
        self.assertIn(event.status, (PlanResult.SUCCESS, PlanResult.STOPPED), event.reason)
        if where == "goal":
            self.assertEqual(event.status, PlanResult.STOPPED, event.reason)
        self.assertIn("map changed", event.reason)

        # Fly it out: until the bridge holds at the end of whatever it flies now.
        self.assertTrue(sg.wait_for(lambda: "finished" in status() and rospy.Time.now().to_sec() > t0 + 0.3 * T,
                                    60.0), status())
        rospy.loginfo("hull penetration max %.3f m over %d samples (worst %s)", watcher.max_penetration,
                      watcher.samples, watcher.worst)
        self.assertLessEqual(watcher.max_penetration, 0.0,
                             f"the hull touched box {watcher.worst} (penetration {watcher.max_penetration:.3f} m)")
        if event.status == PlanResult.SUCCESS:
            self.assertTrue(sg.wait_for(lambda: client.at_goal(goal), 10.0))
        else:
            with lock:
                odom_at_rest = watcher.position
            self.assertGreater(sg.norm(sg.sub(odom_at_rest, centre)), half, "stopped inside the obstacle")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "map_change", MapChangeTest)
