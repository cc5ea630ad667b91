"""What the system rostests of the headless stack watch (imported by the *_test.py scripts
next to it): the robot (odometry + joint states, hull vs boxes), the bridge's ~status and its
setpoints (mavros_msgs/PositionTarget decoded by hand: the package is not installed here), and
flying a scenario's goal through the plan service."""
import os
import struct
import sys
import threading

import rospkg
import rospy
from am_msgs.msg import PlanResult
from std_msgs.msg import String

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("am_bringup"), "scripts"))
import send_scenario_goal as sg  # noqa: E402


def position_target(buff):
    """(stamp s, [x, y, z]) of a serialized mavros_msgs/PositionTarget."""
    _, secs, nsecs, n = struct.unpack_from("<4I", buff, 0)
    off = 16 + n + 1 + 2  # frame_id, coordinate_frame (uint8), type_mask (uint16)
    return secs + 1e-9 * nsecs, list(struct.unpack_from("<3d", buff, off))


class StackClient:
    def __init__(self, boxes=()):
        self.lock = threading.Lock()
        self.statuses, self.setpoints = [], []
        rospy.Subscriber("/bridge/status", String, self._on_status, queue_size=100)
        rospy.Subscriber("/mavros/setpoint_raw/local", rospy.AnyMsg, self._on_setpoint, queue_size=1000)
        self.robot = sg.ros_robot("/planning/robot")
        self.watcher = sg.RobotWatcher(self.robot, rospy.get_param("/planning/joint_names"),
                                       "/mavros/local_position/odom", "/dynamixel_workbench/joint_states", boxes)

    def _on_status(self, m):
        with self.lock:
            self.statuses.append(m.data)

    def _on_setpoint(self, m):
        sp = position_target(m._buff)
        with self.lock:
            self.setpoints.append(sp)

    def status(self):
        with self.lock:
            return self.statuses[-1] if self.statuses else ""

    def fly_goal(self, test, sc):
        """Plans the scenario's goal (executed); asserts success and that the bridge tracks it.
        Returns (goal message, plan service response)."""
        test.assertTrue(sg.wait_for(self.watcher.ready, 60.0), "no odometry / joint states")
        goal = sg.goal_message(sc, "polyhedron")
        res = sg.plan("/planning/plan_to_ee_pose", goal, 60.0)
        test.assertEqual(res.result.status, PlanResult.SUCCESS, res.result.reason)
        pid = res.trajectory.plan_id
        test.assertTrue(sg.wait_for(lambda: self.status().startswith(f"tracking plan {pid}"), 5.0), self.status())
        return goal, res

    def at_goal(self, goal, tolerance=0.05):
        gp = [goal.position.x, goal.position.y, goal.position.z]
        return sg.norm(sg.sub(self.watcher.end_effector()[0], gp)) < tolerance
