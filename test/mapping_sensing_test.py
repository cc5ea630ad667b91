#!/usr/bin/python3
"""Rostest (issue 18, section 2): the mapping nodelet in the headless stack with the simulated
camera (sensing:=camera, S1, hovering at the start): the free bubble at the first odometry (its skin behind the robot is frontier),
~sensor_status OK with clouds inserted, the S1 wall ahead in ~occupied_cells (and nothing
within the robot's reach of the start pose), a frontier in ~frontier."""
import math
import os
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import SensorStatus
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402


class MappingSensingTest(unittest.TestCase):
    def test_map_grows_from_the_camera(self):
        rospy.init_node("mapping_sensing_test")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        start = sc["start"]["position"]
        lock = threading.Lock()
        seen = {"status": None, "cells": [], "frontier": []}

        def keep(key, value):
            with lock:
                seen[key] = value

        rospy.Subscriber("/mapping/sensor_status", SensorStatus, lambda m: keep("status", m), queue_size=5)
        rospy.Subscriber("/mapping/occupied_cells", MarkerArray,
                         lambda a: keep("cells", [(p.x, p.y, p.z) for m in a.markers for p in m.points]), queue_size=2)
        rospy.Subscriber("/mapping/frontier", MarkerArray,
                         lambda a: keep("frontier", [(p.x, p.y, p.z) for m in a.markers for p in m.points]),
                         queue_size=2)

        def status_ok():
            s = seen["status"]
            return s is not None and s.status == SensorStatus.OK and s.clouds_inserted >= 5

        self.assertTrue(sg.wait_for(status_ok, 60.0), f"sensor status: {seen['status']}")
        # The first clouds may come before TF has the arm's frames at their stamps (dropped, with
        # the reason); from then on none.
        dropped_at_start = seen["status"].clouds_dropped
        self.assertTrue(sg.wait_for(lambda: len(seen["cells"]) > 50 and len(seen["frontier"]) > 50, 20.0),
                        f"{len(seen['cells'])} occupied cells, {len(seen['frontier'])} frontier cells")
        with lock:
            cells, frontier, status = list(seen["cells"]), list(seen["frontier"]), seen["status"]
        # The free bubble (1 m, stack.launch): its skin behind the robot, where the camera never looks,
        # is frontier (the bubble was marked before this client could hear the nodelet's log line).
        behind = [f for f in frontier if f[0] < start[0] - 0.5 and 0.8 <= math.dist(f, start) <= 1.0]
        self.assertGreater(len(behind), 50, "no free bubble behind the robot")
        rospy.loginfo("%d frontier cells of the bubble behind the robot; status %d (%s), %d inserted, %d dropped, "
                      "last cloud %.3f s old; %d occupied, %d frontier", len(behind), status.status, status.reason, status.clouds_inserted, status.clouds_dropped,
                      status.last_cloud_age, len(cells), len(frontier))
        self.assertEqual(status.clouds_dropped, dropped_at_start, status.reason)
        self.assertLessEqual(dropped_at_start, 3)
        self.assertGreaterEqual(status.last_cloud_age, 0.0)
        self.assertLess(status.last_cloud_age, 1.0)
        # The wall of S1 (x 0 .. 0.6) is 1 m ahead of the start: its face is in the map.
        wall = [c for c in cells if -0.1 <= c[0] <= 0.7 and abs(c[1]) <= 1.3]
        self.assertGreater(len(wall), 50, f"{len(wall)} wall cells")
        # Nothing within the robot's reach of the start (the bubble; the robot is filtered out).
        near = [c for c in cells if math.dist(c, start) < 0.8]
        self.assertFalse(near, f"occupied cells near the robot: {near[:5]}")
        # The frontier never lies inside the bubble's core.
        self.assertFalse([f for f in frontier if math.dist(f, start) < 0.8])


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "mapping_sensing", MappingSensingTest)
