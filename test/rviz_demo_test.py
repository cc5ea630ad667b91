#!/usr/bin/python3
"""Rostest: off-screen RViz on rviz/demo.rviz after a plan of Scenario 1 shows the corridor and
the trajectory in their configured colours (config/planning.yaml: visualization/corridor_color,
trajectory_color). A screenshot before the plan must not show them, so the colours can only
come from the plan's markers. The PNGs stay in the workspace (~out, default
$ROS_HOME/../rviz_demo.png) for a person to look at."""
import os
import sys
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import PlanResult

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
from rviz_harness import capture, count_colour  # noqa: E402
import send_scenario_goal as sg  # noqa: E402

MIN_PIXELS = 150


def rgb(param):
    c = rospy.get_param(param)
    return tuple(int(round(255 * float(v))) for v in c[:3])


class RvizDemoTest(unittest.TestCase):
    def test_corridor_and_trajectory_visible(self):
        rospy.init_node("rviz_demo_test")
        config = rospy.get_param("~config")
        out = os.path.abspath(rospy.get_param("~out", os.path.join(os.environ.get("ROS_HOME", "/tmp"), "..",
                                                                       "rviz_demo.png")))
        before_png = out.replace(".png", "_before_plan.png")
        colours = {"corridor": rgb("/planning/visualization/corridor_color"),
                   "trajectory": rgb("/planning/visualization/trajectory_color")}
        sc = sg.load_scenario(rospy.get_param("~scenario"))

        before = capture(config, before_png, timeout=60.0)
        base = {k: count_colour(before.histogram, c) for k, c in colours.items()}
        rospy.loginfo("before the plan (%s): %s", before_png, base)

        res = sg.plan("/planning/plan_to_ee_pose", sg.goal_message(sc, "polyhedron"), 60.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)

        shot = capture(config, out, expect=list(colours.values()), timeout=60.0)
        after = {k: count_colour(shot.histogram, c) for k, c in colours.items()}
        rospy.loginfo("after the plan (%s, %d start(s)): %s", out, shot.attempts, after)
        for name, c in colours.items():
            self.assertGreaterEqual(after[name], MIN_PIXELS, f"{name} colour {c} not in {out}: {after[name]} px")
            self.assertGreaterEqual(after[name] - base[name], MIN_PIXELS,
                                    f"{name} colour {c} was already in the frame before the plan "
                                    f"({base[name]} px before, {after[name]} after)")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "rviz_demo", RvizDemoTest)
