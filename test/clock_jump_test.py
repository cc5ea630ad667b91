#!/usr/bin/python3
"""Rostest (issue 10, section 3): simulated time jumps backwards. The headless S1 stack runs on
/use_sim_time with this test publishing /clock (following the wall clock from 1000 s). Mid-flight
the clock is reset 5 s back: nothing crashes, the bridge abandons the trajectory and holds the
last setpoint (saying so on ~status, streaming on with finite setpoints), and the next goal is
planned, flown and reached."""
import math
import os
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospkg
import rospy
import rostest
from am_msgs.msg import PlanResult
from rosgraph_msgs.msg import Clock

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402
from stack_client import StackClient  # noqa: E402

JUMP_S = 5.0


class SimClock:
    """Publishes /clock = 1000 s + wall time since start - total jumps, every 5 ms."""

    def __init__(self):
        self.pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.t0 = time.monotonic()
        self.back = 0.0
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def now(self):
        return 1000.0 + time.monotonic() - self.t0 - self.back

    def run(self):
        while not rospy.is_shutdown():
            self.pub.publish(Clock(clock=rospy.Time.from_sec(self.now())))
            time.sleep(0.005)


class ClockJumpTest(unittest.TestCase):
    def test_clock_reset_mid_flight(self):
        rospy.init_node("clock_jump_test")
        clock = SimClock()
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        client = StackClient()
        status = client.status
        self.assertTrue(sg.wait_for(client.watcher.ready, 60.0))

        # Up on the simulated clock: the simulator back in OFFBOARD, the bridge holding.
        with client.lock:
            client.statuses.clear()
        self.assertTrue(sg.wait_for(lambda: clock.now() > 1002.0 and status().startswith("hold: no trajectory yet"),
                                    30.0), status())
        goal, res = client.fly_goal(self, sc)
        pid, T = res.trajectory.plan_id, res.result.stats.arrival_time_s
        t0 = res.trajectory.header.stamp.to_sec()
        self.assertTrue(sg.wait_for(lambda: clock.now() > t0 + 0.3 * T, T))

        clock.back += JUMP_S  # the simulated clock restarts 5 s back
        rospy.loginfo("clock jumped back %.1f s at tau = %.2f s", JUMP_S, clock.now() + JUMP_S - t0)
        self.assertTrue(sg.wait_for(lambda: "time jumped back" in status() and f"plan {pid} abandoned" in status(),
                                    5.0), status())
        with client.lock:
            n = len(client.setpoints)
        self.assertTrue(sg.wait_for(lambda: len(client.setpoints) > n + 50, 5.0), "the bridge stopped streaming")
        with client.lock:
            self.assertTrue(all(math.isfinite(v) for _, p in client.setpoints for v in p))
        master = rosgraph.Master("/clock_jump_test")
        _, _, manager_pid = xmlrpc.client.ServerProxy(master.lookupNode("/am_manager")).getPid("/clock_jump_test")
        self.assertGreater(manager_pid, 0)

        # Recovery on the next goal.
        res = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)
        pid2, T2 = res.trajectory.plan_id, res.result.stats.arrival_time_s
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"tracking plan {pid2}"), 5.0), status())
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"hold: trajectory of plan {pid2} finished"),
                                    T2 + 10.0), status())
        self.assertTrue(sg.wait_for(lambda: client.at_goal(goal), 10.0),
                        f"end-effector {client.watcher.end_effector()[0]} not at the goal")
        rospy.loginfo("recovered: plan %d flown to the goal after the clock reset", pid2)


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "clock_jump", ClockJumpTest)
