#!/usr/bin/python3
"""Rostest: the planning and bridge nodelets refuse bad or missing parameters with a message
naming each one (and start with the shipped ones). Each case loads config/planning.yaml (or
config/bridge.yaml + a geofence) + config/robot.yaml into a fresh namespace, breaks some keys,
and runs the nodelet standalone."""
import os
import subprocess
import time
import unittest

import rosgraph
import rospkg
import rospy
import rostest
import yaml

CONFIG = os.path.join(rospkg.RosPack().get_path("am_bringup"), "config")


def load(name):
    with open(os.path.join(CONFIG, name)) as f:
        return yaml.safe_load(f)


class PlanningParamsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planning_params_test")
        cls.case = 0

    BRIDGE = ("am_planning/BridgeNodelet", "bridge.yaml")

    def start(self, changes, drop=(), nodelet=("am_planning/PlanningNodelet", "planning.yaml")):
        """Runs the nodelet (type, config file) with its config + robot.yaml, `changes` ({key:
        value}, '/' separated) applied and the keys in `drop` removed. The bridge also gets the
        geofence the launch files give it (S1's map bounds). Returns (process, namespace)."""
        type(self).case += 1
        ns = f"/params_case_{self.case}"
        params = load(nodelet[1])
        params["robot"] = load("robot.yaml")
        if nodelet == self.BRIDGE:
            params["geofence_min"], params["geofence_max"] = [-2.5, -3.5, -0.5], [2.5, 3.5, 3.0]
        for key, value in changes.items():
            node = params
            *path, last = key.split("/")
            for p in path:
                node = node[p]
            node[last] = value
        for key in drop:
            node = params
            *path, last = key.split("/")
            for p in path:
                node = node[p]
            del node[last]
        rospy.set_param(ns, params)
        proc = subprocess.Popen(["rosrun", "nodelet", "nodelet", "standalone", nodelet[0],
                                 f"__name:={ns[1:]}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return proc, ns

    def expect_refused(self, changes, drop, words, nodelet=("am_planning/PlanningNodelet", "planning.yaml")):
        proc, ns = self.start(changes, drop, nodelet)
        try:
            out, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            self.fail(f"the nodelet kept running with bad parameters {changes} {drop}")
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("bad parameters, refusing to start", out)
        for w in words:
            self.assertIn(w, out, f"the message should name {w}:\n{out}")

    def expect_up(self, nodelet, kind, name):
        """The nodelet starts with its shipped config: `name` under its namespace appears among
        the master's publishers (kind 0) or services (kind 2)."""
        proc, ns = self.start({}, (), nodelet)
        try:
            master = rosgraph.Master("/planning_params_test")
            deadline = time.monotonic() + 30
            up = False
            while time.monotonic() < deadline and proc.poll() is None and not up:
                up = any(s[0] == f"{ns}/{name}" for s in master.getSystemState()[kind])
                time.sleep(0.1)
            self.assertTrue(up, f"the nodelet {nodelet[0]} did not come up (exit {proc.poll()})")
        finally:
            proc.terminate()
            proc.wait(timeout=10)

    def test_shipped_config_starts(self):
        self.expect_up(("am_planning/PlanningNodelet", "planning.yaml"), 2, "plan_to_ee_pose")

    def test_shipped_bridge_config_starts(self):
        self.expect_up(self.BRIDGE, 0, "status")

    def test_bridge_without_its_envelope_refuses_to_start(self):
        self.expect_refused({}, ("geofence_min", "limits/v_max", "limits/tolerance", "max_start_offset_m"),
                            ["geofence_min is required", "limits/v_max is required", "limits/tolerance is required",
                             "max_start_offset_m is required"], self.BRIDGE)

    def test_bridge_bad_envelope_values_are_named(self):
        self.expect_refused({"geofence_max": [2.5, 3.5, -1.0], "limits/yaw_rate_max": -0.1, "limits/tolerance": 3.0},
                            (), ["geofence_min", "yaw_rate_max", "limit_tolerance"], self.BRIDGE)

    def test_bad_values_are_named(self):
        self.expect_refused({"envelope": "cube", "limits/v_max": [1.0, 2.0],
                             "visualization/corridor_color": [2.0, 0.0, 0.0]}, (),
                            ["envelope is 'cube'", "limits/v_max must be a list of 3", "corridor_color"])

    def test_missing_and_invalid_robot_keys_are_named(self):
        # The arm is robot_description's chain from robot/base_link to robot/tip_link (issue 22).
        self.expect_refused({"robot/tip_link": "gripper", "joint_names": ["joint1"]}, ("robot/multirotor_mass",),
                            ["robot/multirotor_mass is required", "no link 'gripper'", "joint_names"])

    def test_invalid_planner_limits_are_named(self):
        self.expect_refused({"limits/a_max": [1.0, 0.0, 1.0], "replan_lead_time": 0.0}, ("weights/time",),
                            ["weights/time is required", "replan_lead_time", "a_max[1]"])

    def test_bad_action_keys_are_named(self):
        self.expect_refused({"action/stop_distance_factor": 0.5, "action/position_tolerance": -0.05,
                             "action/stop_attempts": 0}, ("action/settle_timeout",),
                            ["action/settle_timeout is required", "stop_distance_factor must be >= 1",
                             "action/position_tolerance must be > 0", "stop_attempts must be >= 1"])


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "planning_params", PlanningParamsTest)
