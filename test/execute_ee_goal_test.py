#!/usr/bin/python3
"""Rostest of the action server /planning/execute_ee_goal (am_msgs/ExecuteEeGoal) in the
simulated stack (S1), driven as a lab script would drive it, with actionlib's SimpleActionClient:
  - success: SUCCEEDED, feedback planning -> flying -> settling, the measured final end-effector
    error < 5 cm and equal to this test's own measurement (odometry + joints through the FK);
  - infeasible and malformed goals: ABORTED with the planner's reason;
  - cancel mid-flight: the robot's speed (/mavros/local_position/odom) falls below 0.05 m/s
    within the braking time the limits allow (+ the replan lead time and a tracking-lag margin),
    it holds there, and the result is PREEMPTED with the stop plan;
  - preempt: a second goal (from a second client) while the first is flown: the first is
    PREEMPTED, the robot reaches the second (SUCCEEDED, error < 5 cm)."""
import math
import os
import sys
import threading
import time
import unittest

import actionlib
import rospkg
import rospy
import rostest
from actionlib_msgs.msg import GoalStatus
from am_msgs.msg import (EeGoal, ExecuteEeGoalAction, ExecuteEeGoalActionFeedback, ExecuteEeGoalFeedback,
                         ExecuteEeGoalGoal, PlanResult)
from nav_msgs.msg import Odometry

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402

ACTION = "/planning/execute_ee_goal"
# Tracking lag of the simulated PX4 position loop behind a reference that has stopped (s).
TRACKING_LAG = 1.5


def position_goal(x, y, z):
    g = EeGoal()
    g.header.frame_id = "map"
    g.position.x, g.position.y, g.position.z = x, y, z
    g.direction_mode = EeGoal.DIRECTION_NONE
    g.envelope = EeGoal.ENVELOPE_POLYHEDRON
    return g


class ExecuteEeGoalTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("execute_ee_goal_test")
        cls.lock = threading.Lock()
        cls.speed = None  # m/s, from the latest odometry
        cls.last_fast = None  # time.monotonic() of the latest odometry at >= 0.05 m/s
        rospy.Subscriber("/mavros/local_position/odom", Odometry, cls._odom, queue_size=50)
        # Every feedback message as published (a SimpleActionClient drops feedback that comes
        # before send_goal() has returned, such as an immediate PLANNING).
        cls.feedback = []
        rospy.Subscriber(ACTION + "/feedback", ExecuteEeGoalActionFeedback, cls._feedback, queue_size=100)
        cls.scenario = sg.load_scenario(rospy.get_param("~scenario"))
        cls.robot = sg.ros_robot("/planning/robot")
        cls.a_max = rospy.get_param("/planning/limits/a_max")
        cls.lead = rospy.get_param("/planning/replan_lead_time")
        cls.period = 1.0 / rospy.get_param("/planning/action/feedback_rate")
        cls.watcher = sg.RobotWatcher(cls.robot, rospy.get_param("/planning/joint_names"),
                                      rospy.get_param("/planning/odom_topic"),
                                      rospy.get_param("/planning/joint_state_topic"))
        assert sg.wait_for(cls.watcher.ready, 60.0), "no simulated state"
        cls.client = actionlib.SimpleActionClient(ACTION, ExecuteEeGoalAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), f"no action server {ACTION}"
        # The stack is up when a goal is answered with something else than NO_MAP / NO_STATE.
        probe = position_goal(0.0, 0.0, 0.0)
        probe.direction_mode = EeGoal.DIRECTION_FIXED  # zero direction: refused before planning
        deadline = time.monotonic() + 60.0
        while True:
            cls.client.send_goal(ExecuteEeGoalGoal(goal=probe, execute=False))
            assert cls.client.wait_for_result(rospy.Duration(30.0)), "no answer to the probe goal"
            status = cls.client.get_result().plan.status
            if status not in (PlanResult.NO_MAP, PlanResult.NO_STATE) or time.monotonic() > deadline:
                break
            time.sleep(0.5)
        assert status == PlanResult.INVALID_REQUEST, cls.client.get_goal_status_text()

    @classmethod
    def _feedback(cls, msg):
        with cls.lock:
            cls.feedback.append(msg)

    @classmethod
    def _odom(cls, msg):
        v = msg.twist.twist.linear
        with cls.lock:
            cls.speed = math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)
            if cls.speed >= 0.05:
                cls.last_fast = time.monotonic()

    def current_speed(self):
        with self.lock:
            return self.speed

    def wait_at_rest(self, timeout=30.0):
        self.assertTrue(sg.wait_for(lambda: self.current_speed() is not None and self.current_speed() < 0.01, timeout),
                        f"the robot does not come to rest (speed {self.current_speed()})")

    def send(self, client, goal, feedback=None):
        done = threading.Event()
        client.send_goal(ExecuteEeGoalGoal(goal=goal, execute=True), done_cb=lambda s, r: done.set(),
                         feedback_cb=feedback)
        return done

    def check_reached(self, client, goal, timeout):
        self.assertTrue(client.wait_for_result(rospy.Duration(timeout)), "no result in time")
        r = client.get_result()
        self.assertEqual(client.get_state(), GoalStatus.SUCCEEDED, client.get_goal_status_text())
        self.assertEqual(r.plan.status, PlanResult.SUCCESS)
        self.assertGreaterEqual(r.position_error, 0.0)
        self.assertLess(r.position_error, 0.05)
        self.assertEqual(r.direction_error_deg, -1.0, "position-only goal: no direction error")
        # The server's measurement agrees with this test's own (the robot holds still by now).
        ee, _ = self.watcher.end_effector()
        gp = [goal.position.x, goal.position.y, goal.position.z]
        self.assertAlmostEqual(sg.norm(sg.sub(ee, gp)), r.position_error, delta=0.01)
        m = r.measured_ee_position
        self.assertLess(sg.norm(sg.sub(ee, [m.x, m.y, m.z])), 0.01)
        return r

    def test_1_success_with_measured_error(self):
        self.wait_at_rest()
        goal = sg.goal_message(self.scenario, "polyhedron")
        self.assertEqual(goal.direction_mode, EeGoal.DIRECTION_NONE)
        with self.lock:
            n_feedback = len(self.feedback)
        self.send(self.client, goal)
        r = self.check_reached(self.client, goal, 90.0)
        rospy.loginfo("S1 via the action: T = %.2f s, measured ee error %.1f cm", r.plan.stats.arrival_time_s,
                      100 * r.position_error)
        with self.lock:
            mine = [m.feedback for m in self.feedback[n_feedback:]]
        phases = [f.phase for i, f in enumerate(mine) if i == 0 or mine[i - 1].phase != f.phase]
        self.assertEqual(phases, [ExecuteEeGoalFeedback.PLANNING, ExecuteEeGoalFeedback.FLYING,
                                  ExecuteEeGoalFeedback.SETTLING])
        arrivals = [f.time_to_arrival for f in mine if f.phase == ExecuteEeGoalFeedback.FLYING]
        self.assertGreater(len(arrivals), 10)
        self.assertLessEqual(arrivals[0], r.plan.stats.arrival_time_s + self.lead + 0.1)
        self.assertTrue(all(b <= a for a, b in zip(arrivals, arrivals[1:])), "time to arrival must decrease")
        # The distance to the goal shrinks to the measured final error. (The largest one, not the
        # first: on a loaded machine the first feedback can arrive when the flight is well along.)
        self.assertGreater(max(f.ee_distance for f in mine), 1.0)
        self.assertLess(mine[-1].ee_distance, 0.05)

    def test_2_infeasible_and_malformed_goals_are_aborted_with_the_reason(self):
        inside = position_goal(0.3, 0.0, 0.6)  # inside S1's wall (x 0..0.6, z up to 1.2)
        self.send(self.client, inside)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        r = self.client.get_result()
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertNotEqual(r.plan.status, PlanResult.SUCCESS)
        self.assertTrue(r.plan.reason, "a failure needs a reason")
        self.assertEqual(self.client.get_goal_status_text(), r.plan.reason)
        self.assertEqual(r.position_error, -1.0)
        bad = position_goal(1.0, 1.0, 1.0)
        bad.direction_mode = 7
        self.send(self.client, bad)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.assertEqual(self.client.get_result().plan.status, PlanResult.INVALID_REQUEST)
        self.assertIn("direction_mode", self.client.get_goal_status_text())

    def test_3_cancel_mid_flight_stops_within_the_braking_time(self):
        self.wait_at_rest()
        ee, _ = self.watcher.end_effector()
        goal = position_goal(ee[0], ee[1] + 2.5, ee[2])  # 2.5 m along +y, free space behind the wall
        self.send(self.client, goal)
        self.assertTrue(sg.wait_for(lambda: (self.current_speed() or 0.0) > 0.3, 30.0),
                        f"the robot does not speed up (speed {self.current_speed()})")
        v_cancel = self.current_speed()
        t_cancel = time.monotonic()
        self.client.cancel_goal()
        # Braking time the limits allow from v_cancel (a_max per axis; the smallest is the worst
        # case), after the server sees the cancel (one feedback period) and the replan lead time
        # (the stop trajectory starts there), plus the tracking lag.
        braking = v_cancel / min(self.a_max)
        bound = self.period + self.lead + braking + TRACKING_LAG
        # Stopped = below 0.05 m/s and staying there (for `hold` s): a tracking overshoot that
        # turns back passes through zero speed on the way.
        hold = 1.0

        def held():
            with self.lock:
                return self.speed < 0.05 and time.monotonic() - self.last_fast >= hold

        self.assertTrue(sg.wait_for(held, bound + 10.0), "the robot does not stop and hold")
        with self.lock:
            t_stop = self.last_fast - t_cancel
        rospy.loginfo("cancel at %.2f m/s: below 0.05 m/s for good after %.2f s (bound %.2f s = feedback period %.2f"
                      " + lead %.2f + braking %.2f + lag %.2f)", v_cancel, t_stop, bound, self.period, self.lead,
                      braking, TRACKING_LAG)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        stats = self.client.get_result().plan.stats
        rospy.loginfo("cancel result after %.2f s: %s; stop plan T = %.2f s (%s; %d segments, %d evaluations, %.1f ms,"
                      " %d audit repairs)", time.monotonic() - t_cancel, self.client.get_goal_status_text(),
                      stats.arrival_time_s, self.client.get_result().plan.reason, stats.segments, stats.iterations,
                      stats.total_time_ms, stats.audit_repairs)
        self.assertLess(t_stop, bound, f"stopped after {t_stop:.2f} s from {v_cancel:.2f} m/s, bound {bound:.2f} s")
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, self.client.get_goal_status_text())
        r = self.client.get_result()
        self.assertEqual(r.plan.status, PlanResult.SUCCESS, r.plan.reason)
        self.assertIn("stopped and holding", self.client.get_goal_status_text())
        # It holds at the stop plan's end, far from the cancelled goal.
        ee, _ = self.watcher.end_effector()
        f = r.plan.ee_final_position
        self.assertLess(sg.norm(sg.sub(ee, [f.x, f.y, f.z])), 0.05)
        self.assertGreater(r.position_error, 0.5)
        with self.lock:
            self.assertLess(self.last_fast - t_cancel, t_stop + 1e-6, "the robot must hold after the stop")

    def test_4_a_second_goal_preempts_the_first_and_is_reached(self):
        self.wait_at_rest()
        ee, _ = self.watcher.end_effector()
        first = position_goal(ee[0], ee[1] - 2.5, ee[2])
        second = position_goal(ee[0] + 0.3, ee[1] - 1.0, ee[2] + 0.3)
        other = actionlib.SimpleActionClient(ACTION, ExecuteEeGoalAction)  # a second lab script
        self.assertTrue(other.wait_for_server(rospy.Duration(10.0)))
        flying = threading.Event()
        self.send(self.client, first, lambda fb: fb.phase == ExecuteEeGoalFeedback.FLYING and flying.set())
        self.assertTrue(flying.wait(30.0), "the first goal is not flown")
        self.assertTrue(sg.wait_for(lambda: (self.current_speed() or 0.0) > 0.2, 30.0))
        self.send(other, second)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED, self.client.get_goal_status_text())
        self.assertIn("new goal", self.client.get_goal_status_text())
        r = self.check_reached(other, second, 90.0)
        rospy.loginfo("preempted in flight: second goal reached, measured ee error %.1f cm", 100 * r.position_error)


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "execute_ee_goal", ExecuteEeGoalTest)
