#!/usr/bin/python3
"""Rostest of the planning nodelet and the interactive goal in the simulated stack (S1):
  - every goal gets exactly one result on /planning/result, also malformed and infeasible ones;
  - a goal that arrives while flying replans from the reference state: the new trajectory starts
    (header.stamp) where the old one is at that time, with the same position, velocity,
    acceleration, yaw and joints, so the commanded motion is continuous;
  - the interactive marker's menu plans, and its colour and text show the outcome."""
import os
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import CoupledTrajectory, EeGoal, PlanResult
from geometry_msgs.msg import PoseStamped
from visualization_msgs.msg import InteractiveMarkerFeedback, InteractiveMarkerUpdate

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402
from trajectory_eval import sample  # noqa: E402


class PlanningNodeletTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planning_nodelet_test")
        cls.lock = threading.Lock()
        cls.results, cls.trajectories, cls.updates = [], [], []
        rospy.Subscriber("/planning/result", PlanResult, lambda m: cls._store(cls.results, m), queue_size=50)
        rospy.Subscriber("/planning/trajectory", CoupledTrajectory, lambda m: cls._store(cls.trajectories, m),
                         queue_size=10)
        rospy.Subscriber("/goal_marker/update", InteractiveMarkerUpdate, lambda m: cls._store(cls.updates, m),
                         queue_size=50)
        cls.goal_pub = rospy.Publisher("/planning/ee_goal_full", EeGoal, queue_size=5)
        cls.pose_pub = rospy.Publisher("/planning/ee_goal", PoseStamped, queue_size=5)
        cls.feedback_pub = rospy.Publisher("/goal_marker/feedback", InteractiveMarkerFeedback, queue_size=5)
        cls.scenario = sg.load_scenario(rospy.get_param("~scenario"))
        robot = sg.ros_robot("/planning/robot")
        cls.watcher = sg.RobotWatcher(robot, rospy.get_param("/planning/joint_names"),
                                      rospy.get_param("/planning/odom_topic"),
                                      rospy.get_param("/planning/joint_state_topic"))
        assert sg.wait_for(cls.watcher.ready, 60.0), "no simulated state"
        # The stack is up when a plan request is answered with something else than NO_MAP / NO_STATE.
        probe = sg.goal_message(cls.scenario, "polyhedron")
        probe.direction_mode = EeGoal.DIRECTION_FIXED  # zero direction: rejected before planning
        res = sg.plan("/planning/plan_to_ee_pose", probe, 60.0)
        assert res.result.status == PlanResult.INVALID_REQUEST, res.result
        # Its result on the topic too, so later counts start after it.
        assert sg.wait_for(lambda: any(r.goal_id == res.result.goal_id for r in cls.results), 5.0)

    @classmethod
    def _store(cls, lst, m):
        with cls.lock:
            lst.append(m)

    def results_for(self, goal_id):
        with self.lock:
            return [r for r in self.results if r.goal_id == goal_id]

    def wait_new_result(self, n_before, timeout=30.0):
        self.assertTrue(sg.wait_for(lambda: len(self.results) > n_before, timeout), "no result")
        with self.lock:
            return self.results[n_before]

    def test_1_malformed_and_infeasible_goals_get_one_result_each(self):
        self.assertTrue(sg.wait_for(lambda: self.goal_pub.get_num_connections() > 0 and
                                    self.pose_pub.get_num_connections() > 0, 10.0))
        n = len(self.results)
        bad = EeGoal()
        bad.header.frame_id = "map"
        bad.direction_mode = 7
        self.goal_pub.publish(bad)
        r = self.wait_new_result(n)
        self.assertEqual(r.status, PlanResult.INVALID_REQUEST)
        self.assertIn("direction_mode", r.reason)
        # A goal inside the wall of S1 (x 0..0.6, z up to 1.2): a clear failure status with a reason.
        n = len(self.results)
        inside = PoseStamped()
        inside.header.frame_id = "map"
        inside.pose.position.x, inside.pose.position.y, inside.pose.position.z = 0.3, 0.0, 0.6
        inside.pose.orientation.w = 1.0
        self.pose_pub.publish(inside)
        r = self.wait_new_result(n)
        self.assertNotEqual(r.status, PlanResult.SUCCESS)
        self.assertTrue(r.reason, "a failure needs a reason")
        self.assertTrue(sg.wait_for(lambda: len(self.results_for(r.goal_id)) == 1, 2.0))
        self.assertEqual(len(self.results_for(r.goal_id - 1)), 1)

    def test_2_replan_in_flight_is_continuous(self):
        goal = sg.goal_message(self.scenario, "polyhedron")
        res1 = sg.plan("/planning/plan_to_ee_pose", goal, 30.0)
        self.assertEqual(res1.result.status, PlanResult.SUCCESS, res1.result.reason)
        self.assertTrue(sg.wait_for(lambda: len(self.results_for(res1.result.goal_id)) == 1, 5.0))
        traj1 = res1.trajectory
        T1 = sum(traj1.durations)
        # Replan to a nearby goal while the first trajectory is being flown (at about 40 % of it).
        mid = traj1.header.stamp + rospy.Duration(0.4 * T1)
        self.assertTrue(sg.wait_for(lambda: rospy.Time.now() >= mid, T1 + 5.0))
        goal.position.z += 0.15
        res2 = sg.plan("/planning/plan_to_ee_pose", goal, 30.0)
        self.assertEqual(res2.result.status, PlanResult.SUCCESS, res2.result.reason)
        self.assertTrue(sg.wait_for(lambda: len(self.results_for(res2.result.goal_id)) == 1, 5.0))
        traj2 = res2.trajectory
        self.assertGreater(traj2.plan_id, traj1.plan_id)
        t_switch = (traj2.header.stamp - traj1.header.stamp).to_sec()
        self.assertGreater(t_switch, 0.4 * T1)
        self.assertLess(t_switch, T1, "the replan should start while the first trajectory still moves")
        speed = sum(v * v for v in sample(traj1, t_switch, 1)[:3]) ** 0.5
        self.assertGreater(speed, 0.05, "the first trajectory should be moving at the switch")
        # Position continuous up to acceleration (C2); yaw and joints up to their rates (C1: the
        # planner's start state has no yaw / joint acceleration, as in the paper's eq. 20b).
        for deriv, tol, outputs in ((0, 1e-3, range(6)), (1, 1e-3, range(6)), (2, 1e-2, range(3))):
            a, b = sample(traj1, t_switch, deriv), sample(traj2, 0.0, deriv)
            for k in outputs:
                self.assertAlmostEqual(a[k], b[k], delta=tol,
                                       msg=f"derivative {deriv} of output {k} jumps at the switch: {a[k]} vs {b[k]}")
        # The executed trajectory is the new one.
        self.assertTrue(sg.wait_for(lambda: self.trajectories and self.trajectories[-1].plan_id == traj2.plan_id, 5.0))

    def _marker_colour(self):
        """Colour and text of the goal marker's arrow and label in the latest update that has them."""
        with self.lock:
            updates = list(self.updates)
        for u in reversed(updates):
            for m in u.markers:
                if m.name == "ee_goal":
                    ctl = [c for c in m.controls if c.name == "click_to_plan"][0]
                    return ctl.markers[0].color, ctl.markers[1].text
        return None, None

    def test_3_goal_marker_menu_plans_and_shows_outcome(self):
        # Plan from rest: wait until the last executed trajectory has been flown.
        with self.lock:
            last = self.trajectories[-1] if self.trajectories else None
        if last is not None:
            done = last.header.stamp + rospy.Duration(sum(last.durations) + 1.0)
            self.assertTrue(sg.wait_for(lambda: rospy.Time.now() >= done, sum(last.durations) + 30.0))
        n = len(self.results)
        fb = InteractiveMarkerFeedback()
        fb.header.frame_id = "map"
        fb.marker_name = "ee_goal"
        fb.event_type = InteractiveMarkerFeedback.MENU_SELECT
        fb.menu_entry_id = 2  # "Plan (position only)"
        fb.pose.position.x, fb.pose.position.y, fb.pose.position.z = self.scenario["goal"]["ee_position"]
        fb.pose.orientation.w = 1.0
        self.assertTrue(sg.wait_for(lambda: self.feedback_pub.get_num_connections() > 0, 10.0))
        self.feedback_pub.publish(fb)
        r = self.wait_new_result(n, 30.0)
        self.assertEqual(r.status, PlanResult.SUCCESS, r.reason)

        def shows_green():
            c, text = self._marker_colour()
            return c is not None and c.g > 0.9 and c.r < 0.6 and text.startswith("planned")

        self.assertTrue(sg.wait_for(shows_green, 5.0), f"marker shows {self._marker_colour()}")
        # An infeasible goal turns it red with the reason.
        n = len(self.results)
        fb.menu_entry_id = 2
        fb.pose.position.x, fb.pose.position.y, fb.pose.position.z = 0.3, 0.0, 0.6  # inside the wall
        self.feedback_pub.publish(fb)
        r = self.wait_new_result(n, 30.0)
        self.assertNotEqual(r.status, PlanResult.SUCCESS)

        def shows_red():
            c, text = self._marker_colour()
            return c is not None and c.r > 0.9 and c.g < 0.6 and text.startswith("failed") and r.reason in text

        self.assertTrue(sg.wait_for(shows_red, 5.0), f"marker shows {self._marker_colour()}")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "planning_nodelet", PlanningNodeletTest)
