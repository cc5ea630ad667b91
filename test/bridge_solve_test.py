#!/usr/bin/python3
"""Rostest client of bridge_solve.test: the whole stack in one nodelet manager (headless.launch,
scenario S1). While the planning nodelet solves back-to-back plans (execute = false, so the
robot keeps hovering and the bridge keeps streaming its hold), the setpoints on
/mavros/setpoint_raw/local must keep coming at >= min_rate_hz, counted by their header stamps
over the whole solving window, with no gap longer than max_gap_s. The setpoints are read as
raw bytes (rospy.AnyMsg: no Python mavros_msgs needed), and the publisher's type and MD5 are
checked from the connection header."""
import os
import struct
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from am_msgs.msg import PlanResult
from am_msgs.srv import PlanToEePose
from std_msgs.msg import String

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402

POSITION_TARGET_MD5 = "dedb0081aaf8cb20209737746bb49117"  # mavros_msgs/PositionTarget (ROS 1)


class BridgeDuringSolveTest(unittest.TestCase):
    def test_setpoint_rate_while_solving(self):
        rospy.init_node("bridge_solve_test")
        scenario = rospy.get_param("~scenario")
        min_rate = rospy.get_param("~min_rate_hz", 45.0)
        max_gap = rospy.get_param("~max_gap_s", 0.1)
        min_solving = rospy.get_param("~min_solving_s", 2.0)
        lock = threading.Lock()
        stamps, conn, status = [], {}, [""]

        def on_setpoint(m):
            # PositionTarget starts with std_msgs/Header: uint32 seq, uint32 secs, uint32 nsecs.
            _, secs, nsecs = struct.unpack_from("<III", m._buff, 0)
            with lock:
                stamps.append(secs + 1e-9 * nsecs)
                conn.update(m._connection_header)

        def on_status(m):
            with lock:
                status[0] = m.data

        rospy.Subscriber("/mavros/setpoint_raw/local", rospy.AnyMsg, on_setpoint, queue_size=5000)
        rospy.Subscriber("/bridge/status", String, on_status, queue_size=10)
        self.assertTrue(sg.wait_for(lambda: status[0].startswith("hold:") and len(stamps) > 10, 60.0),
                        f"bridge not streaming (status '{status[0]}')")
        self.assertEqual(conn.get("type"), "mavros_msgs/PositionTarget")
        self.assertEqual(conn.get("md5sum"), POSITION_TARGET_MD5)

        goal = sg.goal_message(sg.load_scenario(scenario), "polyhedron")
        # Plans without execution, back to back, until enough solving time was seen.
        first = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)  # waits for map and state
        self.assertNotIn(first.result.status, (PlanResult.NO_MAP, PlanResult.NO_STATE), first.result.reason)
        call = rospy.ServiceProxy("/planning/plan_to_ee_pose", PlanToEePose)
        t_begin = rospy.Time.now().to_sec()
        solving_ms, solves = 0.0, 0
        deadline = time.monotonic() + 60.0
        while solving_ms < 1000.0 * min_solving and time.monotonic() < deadline:
            res = call(goal=goal, execute=False)
            solving_ms += res.result.stats.total_time_ms
            solves += 1
        t_end = rospy.Time.now().to_sec()
        self.assertTrue(sg.wait_for(lambda: stamps and stamps[-1] > t_end, 5.0))
        with lock:
            window = sorted(s for s in stamps if t_begin <= s <= t_end)
        duration = t_end - t_begin
        rate = len(window) / duration
        gaps = [b - a for a, b in zip(window, window[1:])]
        worst = max(gaps) if gaps else float("inf")
        rospy.loginfo("%d solves, %.1f s solving in a %.1f s window: setpoints %.1f Hz, longest gap %.3f s",
                      solves, solving_ms / 1000.0, duration, rate, worst)
        print(f"bridge during solves: {solves} solves, {solving_ms / 1000.0:.1f} s solving in {duration:.1f} s, "
              f"setpoint rate {rate:.1f} Hz, longest gap {worst * 1000:.0f} ms")
        self.assertGreaterEqual(solving_ms / 1000.0, 0.5 * duration, "the planner was not busy for most of the window")
        self.assertGreaterEqual(rate, min_rate)
        self.assertLessEqual(worst, max_gap)


if __name__ == "__main__":
    rostest.rosrun("am_bringup", "bridge_solve", BridgeDuringSolveTest)
