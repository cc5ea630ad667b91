#!/usr/bin/python3
"""Rostest: the full closed loop in simulation. A scenario's end-effector goal goes into the
planning nodelet; the bridge streams the trajectory to the simulator. The simulated end-effector
must end within ~tolerance of the goal (and within ~direction_tolerance_deg of a fixed approach
direction) by T + ~settle_time, and the simulated robot's full hull (body vertices, shoulder,
elbow, end-effector, rotated by the simulated attitude) must never touch an obstacle box."""
import os
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import CoupledTrajectory, PlanResult

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402


class FullLoopTest(unittest.TestCase):
    def test_flies_scenario_goal(self):
        rospy.init_node("full_loop_test")
        scenario = rospy.get_param("~scenario")
        tol = rospy.get_param("~tolerance", 0.05)
        dir_tol = rospy.get_param("~direction_tolerance_deg", 5.0)
        settle = rospy.get_param("~settle_time", 5.0)
        sc = sg.load_scenario(scenario)
        boxes = sg.scenario_boxes(sc)
        self.assertTrue(boxes, f"{scenario} has no obstacle boxes: the collision check would be vacuous")
        robot = sg.ros_robot("/planning/robot")
        joints = rospy.get_param("~joints", 2)  # the arm's, as robot_description has it
        self.assertEqual(robot.dof, joints, "robot_description has another arm than the test expects")
        self.assertEqual(len(rospy.get_param("/planning/joint_names")), joints)
        watcher = sg.RobotWatcher(robot, rospy.get_param("/planning/joint_names"),
                                  rospy.get_param("/planning/odom_topic"),
                                  rospy.get_param("/planning/joint_state_topic"), boxes)
        results, trajectories, lock = [], [], threading.Lock()

        def on_result(m):
            with lock:
                results.append(m)

        def on_traj(m):
            with lock:
                trajectories.append(m)

        rospy.Subscriber("/planning/result", PlanResult, on_result, queue_size=20)
        rospy.Subscriber("/planning/trajectory", CoupledTrajectory, on_traj, queue_size=5)
        self.assertTrue(sg.wait_for(watcher.ready, 60.0), "no odometry / joint states from the simulator")
        start_pos = watcher.position
        sp = sc["start"]["position"]
        self.assertLess(sg.norm(sg.sub(start_pos, sp)), 0.05, f"simulator starts at {start_pos}, scenario at {sp}")

        goal = sg.goal_message(sc, "polyhedron")
        gp = [goal.position.x, goal.position.y, goal.position.z]
        res = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)
        r = res.result
        self.assertEqual(r.status, PlanResult.SUCCESS, f"plan failed: {r.status} {r.reason}")
        T = r.stats.arrival_time_s
        self.assertGreater(T, 1.0)
        t0 = res.trajectory.header.stamp
        rospy.loginfo("planned in %.1f ms, T = %.2f s", r.stats.total_time_ms, T)

        # The executed trajectory is the one on ~trajectory; the goal got exactly one result.
        self.assertTrue(sg.wait_for(lambda: any(m.plan_id == res.trajectory.plan_id for m in trajectories), 5.0),
                        "the trajectory was not published on /planning/trajectory")
        self.assertTrue(sg.wait_for(lambda: any(m.goal_id == r.goal_id for m in results), 5.0))

        deadline = t0 + rospy.Duration(T + settle)
        arrived = lambda: sg.norm(sg.sub(watcher.end_effector()[0], gp)) <= tol  # noqa: E731
        ok = sg.wait_for(lambda: rospy.Time.now() >= t0 + rospy.Duration(T) and arrived(),
                         (deadline - rospy.Time.now()).to_sec() + 0.5, period=0.02)
        judged = (rospy.Time.now() - t0).to_sec()
        ee, direction = watcher.end_effector()
        err = sg.norm(sg.sub(ee, gp))
        derr = sg.direction_error_deg(goal, direction)
        rospy.loginfo("judged at t = %.2f s (T = %.2f s): ee error %.1f cm, direction error %s, "
                      "hull penetration max %.3f m over %d samples", judged, T, 100 * err, derr,
                      watcher.max_penetration, watcher.samples)
        self.assertTrue(ok, f"end-effector {ee} not within {tol} m of {gp} by T + {settle} s (error {err:.3f} m)")
        if derr is not None:
            self.assertLessEqual(derr, dir_tol, f"approach direction off by {derr:.2f} deg")
        self.assertGreater(watcher.samples, 10 * T, "too few odometry samples for the collision check")
        self.assertLessEqual(watcher.max_penetration, 0.0,
                             f"robot hull touched obstacle box {watcher.worst} (penetration {watcher.max_penetration:.3f} m)")
        with lock:
            mine = [m for m in results if m.goal_id == r.goal_id]
        self.assertEqual(len(mine), 1, "the goal must get exactly one result")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "full_loop", FullLoopTest)
