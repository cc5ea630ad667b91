#!/usr/bin/python3
"""Rostest of recorded flights (issue 21): headless.launch with record:=true (flight_report.test)
records a bag while S1 is flown through planning/execute_ee_goal; the test then stops the
recorder (the bag is closed), runs `flight_report BAG --out DIR` and checks the report against
the run: the final end-effector error against the action's measured error, the number of
trajectories and results against those the test saw, the obstacles against the scenario's
boxes, the clearance positive, the joint ranges inside the limits, every figure written."""
import glob
import json
import os
import subprocess
import sys
import threading
import time
import unittest

import actionlib
import rosnode
import rospkg
import rospy
import rostest
from am_msgs.msg import CoupledTrajectory, ExecuteEeGoalAction, ExecuteEeGoalGoal, PlanResult

SCRIPTS = os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts")
sys.path.insert(0, SCRIPTS)
import send_scenario_goal as sg  # noqa: E402


class FlightReportTest(unittest.TestCase):
    def test_recorded_flight_report(self):
        rospy.init_node("flight_report_test")
        record_dir = rospy.get_param("~record_dir")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        lock = threading.Lock()
        seen = {"traj": [], "results": []}
        def keep(key, value):
            with lock:
                seen[key].append(value)

        rospy.Subscriber("/planning/trajectory", CoupledTrajectory, lambda m: keep("traj", m.plan_id), queue_size=20)
        rospy.Subscriber("/planning/result", PlanResult, lambda m: keep("results", m.status), queue_size=20)

        # The recorder of this launch: the bag it is writing now.
        active = []
        self.assertTrue(sg.wait_for(lambda: active.extend(glob.glob(os.path.join(record_dir, "flight_*.bag.active")))
                                    or bool(active), 60.0), f"no bag being recorded in {record_dir}")
        bag = active[0][:-len(".active")]

        client = actionlib.SimpleActionClient("/planning/execute_ee_goal", ExecuteEeGoalAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(60.0)))
        self.assertTrue(sg.wait_for_offboard(60.0))
        goal = sg.goal_message(sc, "polyhedron")
        deadline = time.monotonic() + 60.0
        while True:  # until the stack answers with more than NO_MAP / NO_STATE
            client.send_goal(ExecuteEeGoalGoal(goal=goal, execute=True))
            self.assertTrue(client.wait_for_result(rospy.Duration(120.0)), "no action result")
            result = client.get_result()
            if result.plan.status not in (PlanResult.NO_MAP, PlanResult.NO_STATE) or time.monotonic() > deadline:
                break
            time.sleep(0.5)
        self.assertEqual(result.plan.status, PlanResult.SUCCESS, result.plan.reason)
        self.assertLess(result.position_error, 0.05)
        rospy.sleep(0.5)  # a little hover after the result, recorded too

        # Stop the recorder: rosbag closes the bag on shutdown.
        rosnode.kill_nodes(["/flight_recorder"])
        self.assertTrue(sg.wait_for(lambda: os.path.isfile(bag) and not os.path.exists(bag + ".active"), 30.0),
                        f"the recorder did not close {bag}")

        out = os.path.join(record_dir, "report_" + os.path.basename(bag)[:-4])
        run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "flight_report"), bag, "--out", out],
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        with open(os.path.join(out, "report.json")) as f:
            rep = json.load(f)

        # The report against the run.
        self.assertAlmostEqual(rep["final_ee_error_m"], result.position_error, delta=0.02)
        self.assertLess(rep["final_ee_error_m"], 0.05)
        with lock:
            trajectories, results = list(seen["traj"]), list(seen["results"])
        self.assertEqual(rep["trajectories"], len(trajectories))
        self.assertGreaterEqual(len(rep["results"]), 1)
        self.assertIn("SUCCESS", [r["status"] for r in rep["results"]])
        self.assertEqual(len(rep["results"]), len(results))
        self.assertEqual(rep["obstacle_source"], "/mapping/boxes")
        self.assertEqual(rep["obstacles"], len(sg.scenario_boxes(sc)))
        self.assertEqual(rep["contact_samples"], 0)
        self.assertGreater(rep["min_clearance_m"], 0.0)
        self.assertLess(rep["min_clearance_m"], 1.0)
        self.assertEqual(len(rep["action_results"]), 1)
        self.assertAlmostEqual(rep["action_results"][-1]["position_error_m"], result.position_error, places=6)
        self.assertGreater(rep["duration_s"], 5.0)
        self.assertLess(rep["max_tracking_error_m"], 0.2)
        for k in range(2):
            lo, hi = rep["joint_range_seen"][k]
            self.assertGreaterEqual(lo, rep["joint_min"][k] - 1e-3)
            self.assertLessEqual(hi, rep["joint_max"][k] + 1e-3)
        for name in rep["figures"].values():
            path = os.path.join(out, name)
            self.assertTrue(os.path.getsize(path) > 5000, f"{path} missing or empty")
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        with open(os.path.join(out, "report.md")) as f:
            md = f.read()
        for fig in rep["figures"].values():
            self.assertIn("](%s)" % fig, md)
        self.assertIn("final end-effector error", md)


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "flight_report", FlightReportTest)
