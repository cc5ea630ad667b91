#!/usr/bin/python3
"""Rostest: RViz, started off-screen by the harness, draws the MarkerArray of our mapping nodelet."""
import os
import sys
import unittest

import rospy
import rostest
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rviz_harness import capture, count_saturated  # noqa: E402


class RvizOffscreenTest(unittest.TestCase):
    def test_draws_mapping_markers(self):
        rospy.init_node("rviz_offscreen_test")
        topic = rospy.get_param("~topic", "/mapping/occupied_cells")
        markers = rospy.wait_for_message(topic, MarkerArray, timeout=60.0)
        self.assertGreater(len(markers.markers), 0, f"{topic} carried no marker")
        config = rospy.get_param("~config")
        out = rospy.get_param("~out", os.path.join(os.environ.get("ROS_HOME", "/tmp"), "..", "rviz_foundation.png"))
        shot = capture(config, os.path.abspath(out), timeout=60.0, min_coloured=500)
        coloured = count_saturated(shot.histogram)
        rospy.loginfo("screenshot %s: %d colours, %d coloured pixels, %d start(s)", shot.path,
                      len(shot.histogram), coloured, shot.attempts)
        # Background and grid are grey: coloured pixels can only come from the markers.
        self.assertGreater(coloured, 500, f"no marker visible in {shot.path}")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "rviz_offscreen", RvizOffscreenTest)
