#!/usr/bin/python3
"""Rostest (issue 10, section 3): split managers as real.launch's run_planning / run_bridge
set them up, the bridge (and here the simulator) in their own manager. The planning manager
is killed (SIGKILL) mid-flight: the bridge never stops streaming (>= 45 Hz, every setpoint
finite and no jump beyond 1.05 v_max over its period), finishes the trajectory it had
accepted, and the robot arrives; its status says so."""
import math
import os
import signal
import struct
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
from std_msgs.msg import String

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402


def position_target(buff):
    """(stamp, [x, y, z]) of a serialized mavros_msgs/PositionTarget (not installed here)."""
    _, secs, nsecs, n = struct.unpack_from("<4I", buff, 0)
    off = 16 + n + 1 + 2  # frame_id, coordinate_frame (uint8), type_mask (uint16)
    return secs + 1e-9 * nsecs, list(struct.unpack_from("<3d", buff, off))


class SplitManagersTest(unittest.TestCase):
    def test_bridge_outlives_the_planning_manager(self):
        rospy.init_node("split_managers_test")
        sc = sg.load_scenario(rospy.get_param("~scenario"))
        lock = threading.Lock()
        setpoints, statuses = [], []

        def on_setpoint(m):
            with lock:
                setpoints.append(position_target(m._buff))

        def on_status(m):
            with lock:
                statuses.append(m.data)

        rospy.Subscriber("/mavros/setpoint_raw/local", rospy.AnyMsg, on_setpoint, queue_size=1000)
        rospy.Subscriber("/bridge/status", String, on_status, queue_size=100)
        robot = sg.Robot(rospy.get_param("/planning/robot"))
        watcher = sg.RobotWatcher(robot, rospy.get_param("/planning/joint_names"),
                                  "/mavros/local_position/odom", "/dynamixel_workbench/joint_states")
        self.assertTrue(sg.wait_for(watcher.ready, 60.0))

        def status():
            with lock:
                return statuses[-1] if statuses else ""

        goal = sg.goal_message(sc, "polyhedron")
        res = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)
        self.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)
        pid, T = res.trajectory.plan_id, res.result.stats.arrival_time_s
        t0 = res.trajectory.header.stamp.to_sec()
        self.assertTrue(sg.wait_for(lambda: status().startswith(f"tracking plan {pid}"), 5.0), status())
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
        gp = [goal.position.x, goal.position.y, goal.position.z]
        self.assertTrue(sg.wait_for(lambda: sg.norm(sg.sub(watcher.end_effector()[0], gp)) < 0.05, 5.0),
                        f"end-effector {watcher.end_effector()[0]} not at {gp}")
        t_end = rospy.Time.now().to_sec() + 2.0
        self.assertTrue(sg.wait_for(lambda: setpoints and setpoints[-1][0] > t_end, 5.0))

        # It never stopped streaming, and no setpoint jumped.
        with lock:
            after = [s for s in setpoints if t_kill <= s[0] <= t_end]
            allsp = list(setpoints)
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
