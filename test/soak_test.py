#!/usr/bin/python3
"""Rostest: a short soak (tools/bench/soak.py, issue 10 section 6) so the bench's 300-goal soak
cannot rot: ~goals consecutive goals on the accelerated headless S2-A stack; every check of the
soak must pass (one result per goal, successes flown and reached within 5 cm, the infeasible goal
refused, no hull contact; the manager's RSS is measured, but 10 goals cannot tell a leak from
the allocator's ups and downs, so only the bench judges it), and most feasible goals must succeed."""
import os
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "..", "tools", "bench"))
import soak  # noqa: E402


class SoakTest(unittest.TestCase):
    def test_short_soak(self):
        rospy.init_node("soak_test")
        goals = int(rospy.get_param("~goals", 10))
        with tempfile.TemporaryDirectory() as data:
            res = soak.run_soak(goals, 1, rospy.get_param("~scenario"), data, log=rospy.loginfo, check_rss=False)
        res.pop("per_goal")
        rospy.loginfo("soak: %s", res)
        self.assertEqual(res["goals"], goals)
        self.assertEqual(res["failures"], [], res)
        self.assertTrue(res["results"]["exactly_one_per_goal"])
        self.assertEqual(sum(k["sent"] for k in res["infeasible"].values()), goals // 10)
        self.assertGreaterEqual(res["feasible"]["succeeded"], 0.7 * res["feasible"]["sent"], res["feasible"])
        self.assertGreater(res["contact"]["samples"], 100)
        self.assertGreater(res["rss_kb"]["at_last"], 0)  # measured (judged only by the 300-goal bench run)


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "soak", SoakTest)
