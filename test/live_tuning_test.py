#!/usr/bin/python3
"""Rostest of live tuning (issue 21) in the simulated stack (S1), through the dynamic_reconfigure
client (what dynparam and rqt_reconfigure use):
  - both servers start from the validated YAML (planning.yaml, bridge.yaml), not the .cfg defaults;
  - a value the configuration's validation rejects is refused: the server keeps (and reports)
    the previous value and ~tuning_status publishes the reason (planning: weight_time 0; bridge:
    a limit above the one loaded at start);
  - the bridge's envelope tightens live (~envelope) and the planner plans within it: the next
    plan keeps to the tightened velocity limits and the bridge flies it (no refusal)."""
import os
import sys
import threading
import unittest

import dynamic_reconfigure.client
import rospkg
import rospy
import rostest
from am_msgs.msg import Envelope, PlanResult, TuningStatus
from std_msgs.msg import UInt32

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402
from trajectory_eval import sample  # noqa: E402


class LiveTuningTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node("live_tuning_test")
        self.lock = threading.Lock()
        self.status = {"planning": [], "bridge": []}
        self.envelopes, self.active, self.refused = [], [0], [0]
        rospy.Subscriber("/planning/tuning_status", TuningStatus, lambda m: self._store("planning", m), queue_size=20)
        rospy.Subscriber("/bridge/tuning_status", TuningStatus, lambda m: self._store("bridge", m), queue_size=20)
        rospy.Subscriber("/bridge/envelope", Envelope, lambda m: self._keep(self.envelopes, m), queue_size=5)
        rospy.Subscriber("/bridge/active_plan", UInt32, lambda m: self._set(self.active, m.data), queue_size=5)
        rospy.Subscriber("/bridge/refused_count", UInt32, lambda m: self._set(self.refused, m.data), queue_size=5)

    def _store(self, who, m):
        with self.lock:
            self.status[who].append(m)

    def _keep(self, store, m):
        with self.lock:
            store.append(m)

    def _set(self, box, value):
        with self.lock:
            box[0] = value

    def _last_status(self, who):
        with self.lock:
            return self.status[who][-1] if self.status[who] else None

    def _wait_status(self, who, accepted, text, timeout=10.0):
        def found():
            with self.lock:
                return any(m.accepted == accepted and text in m.reason for m in self.status[who])
        ok = sg.wait_for(found, timeout)
        last = self._last_status(who)
        self.assertTrue(ok, f"{who}: no tuning status accepted={accepted} with '{text}' "
                            f"(last: {last.accepted if last else None} '{last.reason if last else ''}')")

    def _clear(self):
        with self.lock:
            self.status = {"planning": [], "bridge": []}

    def test_live_tuning(self):
        planning = dynamic_reconfigure.client.Client("/planning", timeout=60)
        bridge = dynamic_reconfigure.client.Client("/bridge", timeout=60)

        # Started from the YAML.
        p0, b0 = planning.get_configuration(timeout=10), bridge.get_configuration(timeout=10)
        self.assertAlmostEqual(p0["weight_time"], rospy.get_param("/planning/weights/time"))
        self.assertAlmostEqual(p0["weight_jerk"], rospy.get_param("/planning/weights/jerk"))
        self.assertAlmostEqual(p0["replan_lead_time"], rospy.get_param("/planning/replan_lead_time"))
        loaded_v = rospy.get_param("/bridge/limits/v_max")
        self.assertAlmostEqual(b0["v_max_x"], loaded_v[0])
        self.assertAlmostEqual(b0["yaw_rate_max"], rospy.get_param("/bridge/limits/yaw_rate_max"))

        # Refused: the previous value stays, the reason is published.
        self._clear()
        got = planning.update_configuration({"weight_time": 0.0})
        self.assertAlmostEqual(got["weight_time"], p0["weight_time"])
        self._wait_status("planning", False, "time")
        got = bridge.update_configuration({"v_max_x": loaded_v[0] + 0.5})
        self.assertAlmostEqual(got["v_max_x"], loaded_v[0])
        self._wait_status("bridge", False, "loosen")
        self.assertAlmostEqual(bridge.get_configuration(timeout=10)["v_max_x"], loaded_v[0])

        # Accepted: a weight, and the envelope tightened; the planner takes the tighter limits.
        self._clear()
        got = planning.update_configuration({"weight_time": 2.0})
        self.assertAlmostEqual(got["weight_time"], 2.0)
        self._wait_status("planning", True, "time 2")
        tight = 0.4
        got = bridge.update_configuration({"v_max_x": tight, "v_max_y": tight})
        self.assertAlmostEqual(got["v_max_x"], tight)
        self._wait_status("bridge", True, "v_max")
        self.assertTrue(sg.wait_for(lambda: self.envelopes and abs(self.envelopes[-1].v_max[0] - tight) < 1e-9, 10.0),
                        "no /bridge/envelope with the tightened v_max")
        self.assertAlmostEqual(self.envelopes[-1].loaded_v_max[0], loaded_v[0])
        self._wait_status("planning", True, "planning within v_max [%g %g" % (tight, tight))

        # The next plan keeps to the live envelope, and the bridge flies it.
        refused_before = self.refused[0]
        goal = sg.goal_message(sg.load_scenario(rospy.get_param("~scenario")), "polyhedron")
        res = sg.plan("/planning/plan_to_ee_pose", goal, 90.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)
        traj = res.trajectory
        T = sum(traj.durations)
        v_peak = [max(abs(sample(traj, T * k / 400.0, 1)[d]) for k in range(401)) for d in range(2)]
        for d in range(2):
            self.assertLessEqual(v_peak[d], tight * 1.05, f"axis {d}: peak |v| {v_peak[d]:.3f} m/s > {tight} m/s")
        self.assertTrue(sg.wait_for(lambda: self.active[0] == traj.plan_id, 20.0),
                        f"the bridge does not fly plan {traj.plan_id} (active {self.active[0]})")
        self.assertEqual(self.refused[0], refused_before, "the bridge refused a trajectory")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "live_tuning", LiveTuningTest)
