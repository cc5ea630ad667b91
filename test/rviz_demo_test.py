#!/usr/bin/python3
"""Rostest: off-screen RViz on rviz/demo.rviz after a plan of Scenario 1 shows the corridor and
the trajectory in their configured colours (config/planning.yaml: visualization/corridor_color,
trajectory_color). A screenshot before the plan must not show them, so the colours can only
come from the plan's markers. The PNGs stay in the workspace (~out, default
$ROS_HOME/../rviz_demo.png) for a person to look at."""
import os
import sys
import time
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
GOAL_PLANNED = (128, 255, 128)  # the goal marker's "planned" light green (goal_marker_nodelet.cpp)
VOXEL_LOW = (204, 0, 255)       # the map voxels' colour at the lowest heights (octomap_server's height hue)


def strict_count(hist, rgb):
    """Pixels of exactly this colour up to light shading: the paths and corridor edges are
    unlit lines, so they show their configured colour; darker or greyer pixels do not count."""
    return count_colour(hist, rgb, tol=20, min_shade=0.7)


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

        # Wait until the map voxels are drawn, so "absent before the plan" means distinctive.
        before = capture(config, before_png, expect=[VOXEL_LOW], timeout=60.0)
        base = {k: strict_count(before.histogram, c) for k, c in colours.items()}
        rospy.loginfo("before the plan (%s, voxels %s): %s", before_png,
                      "drawn" if not before.missing else "NOT seen", base)

        res = sg.plan("/planning/plan_to_ee_pose", sg.goal_message(sc, "polyhedron"), 60.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)

        # Also wait for the interactive goal (green once planned), so the picture shows it too.
        # The harness's loose colour match can take the first frame, before RViz has drawn the
        # latched markers (a loaded machine; background greys pass for the pale corridor colour
        # at low shade): then the strict counts are short and a new start is captured.
        deadline = time.monotonic() + 120.0
        while True:
            shot = capture(config, out, expect=list(colours.values()) + [GOAL_PLANNED], timeout=60.0)
            after = {k: strict_count(shot.histogram, c) for k, c in colours.items()}
            if min(after.values()) >= MIN_PIXELS or time.monotonic() > deadline:
                break
            rospy.logwarn("the markers are not drawn yet (%s): capturing again", after)
        rospy.loginfo("after the plan (%s, %d start(s)): %s", out, shot.attempts, after)
        rospy.loginfo("goal marker green: %d px before, %d after", count_colour(before.histogram, GOAL_PLANNED),
                      count_colour(shot.histogram, GOAL_PLANNED))
        for name, c in colours.items():
            self.assertLess(base[name], MIN_PIXELS // 3,
                            f"{name} colour {c} is not distinctive: {base[name]} px of it before any plan")
            self.assertGreaterEqual(after[name], MIN_PIXELS, f"{name} colour {c} not in {out}: {after[name]} px")
            self.assertGreaterEqual(after[name] - base[name], MIN_PIXELS,
                                    f"{name} colour {c} was already in the frame before the plan "
                                    f"({base[name]} px before, {after[name]} after)")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "rviz_demo", RvizDemoTest)
