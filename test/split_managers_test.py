#!/usr/bin/python3
"""Rostest (issue 10, section 3): split managers as real.launch's run_planning / run_bridge
set them up, the bridge (and here the simulator) in their own manager. The planning manager
is killed (SIGKILL) mid-flight: the bridge never stops streaming (>= 45 Hz, every setpoint
finite and no jump beyond 1.05 v_max over its period), finishes the trajectory it had
accepted, and the robot arrives; its status says so."""
import math
import os
import signal
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402
from stack_client import StackClient  # noqa: E402


class SplitManagersTest(unittest.TestCase):
    def test_bridge_outlives_the_planning_manager(self):
        rospy.init_node("split_managers_test")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        client = StackClient()
        status = client.status
        goal, res = client.fly_goal(self, sc)
        pid, T = res.trajectory.plan_id, res.result.stats.arrival_time_s
        t0 = res.trajectory.header.stamp.to_sec()
        self.assertTrue(sg.wait_for(lambda: rospy.Time.now().to_sec() > t0 + 0.3 * T, T))

        # Kill the planning manager (mapping + planning + goal marker) outright.
        master = rosgraph.Master("/split_managers_test")
        uri = master.lookupNode("/am_manager")
        _, _, pid_manager = xmlrpc.client.ServerProxy(uri).getPid("/split_managers_test")
        os.kill(pid_manager, signal.SIGKILL)
        t_kill = rospy.Time.now().to_sec()
        rospy.loginfo("killed /am_manager (pid %d) at tau = %.2f s of %.2f s", pid_manager, t_kill - t0, T)

        def gone():
            try:
                master.lookupNode("/am_manager")
                xmlrpc.client.ServerProxy(uri).getPid("/split_managers_test")
                return False
            except Exception:  # noqa: BLE001 - unreachable or unregistered: dead
                return True
        self.assertTrue(sg.wait_for(gone, 10.0), "the planning manager is still alive")

        # The bridge finishes the trajectory it had and the robot arrives.
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"hold: trajectory of plan {pid} finished"),
                                    t0 + T + 10.0 - rospy.Time.now().to_sec()), status())
        self.assertTrue(sg.wait_for(lambda: client.at_goal(goal), 5.0),
                        f"end-effector {client.watcher.end_effector()[0]} not at the goal")
        t_end = rospy.Time.now().to_sec() + 2.0
        self.assertTrue(sg.wait_for(lambda: client.setpoints and client.setpoints[-1][0] > t_end, 5.0))

        # It never stopped streaming, and no setpoint jumped.
        with client.lock:
            after = [s for s in client.setpoints if t_kill <= s[0] <= t_end]
            allsp = list(client.setpoints)
        rate = len(after) / (t_end - t_kill)
        rospy.loginfo("after the kill: %d setpoints in %.1f s (%.1f Hz); status '%s'", len(after), t_end - t_kill,
                      rate, status())
        self.assertGreaterEqual(rate, 45.0)
        gaps = [b[0] - a[0] for a, b in zip(after, after[1:])]
        self.assertLess(max(gaps), 0.1, "a gap in the setpoint stream")
        for (ta, pa), (tb, pb) in zip(allsp, allsp[1:]):
            self.assertTrue(all(math.isfinite(v) for v in pb))
            for k in range(3):
                self.assertLessEqual(abs(pb[k] - pa[k]), 1.05 * 1.5 * (tb - ta) + 0.03, f"setpoint jump at {tb}")


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "split_managers", SplitManagersTest)
