#!/usr/bin/python3
"""Sends a scenario's end-effector goal to the planning nodelet once the stack is up, and
(with --wait) watches the robot fly it and prints the outcome.

    send_scenario_goal.py --scenario config/scenarios/s1.yaml [--wait] [--envelope polyhedron|sphere]

Prints plan time, arrival time T, and the final end-effector position and direction errors
measured on the robot (odometry + joint states through the arm's forward kinematics, with the
robot geometry read from the planning nodelet's robot/ parameters). Exit status: 0 when the
plan succeeded (and, with --wait, the end-effector settled within the tolerances by T + the
settle time), 1 otherwise, 2 on bad input.

Also a module: the tests import its kinematics, hull-versus-box check and helpers.
"""
import argparse
import math
import sys
import threading
import time

import yaml

# ---------------------------------------------------------------- geometry (pure python)


def quat_to_matrix(x, y, z, w):
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mat_vec(R, v):
    return [R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
            R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
            R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]]


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def scale(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def _rpy_matrix(r, p, y):
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def _axis_matrix(a, q):
    """Rotation by q about the unit axis a (Rodrigues)."""
    c, s, x, y, z = math.cos(q), math.sin(q), a[0], a[1], a[2]
    return [[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
            [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
            [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]]


def _mat_mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


class Robot:
    """The aerial manipulator's geometry (REFERENCE.md section 2): the body vertices from the
    robot/ parameters and the arm from the URDF (robot_description): the chain from base_link
    (robot/base_link) to end_effector (robot/tip_link), any number of revolute joints. A test's
    own reading of the URDF (xml.etree), independent of the planner's (urdfdom)."""

    def __init__(self, params, urdf_xml):
        import xml.etree.ElementTree as ET
        self.body_vertices = [[float(c) for c in v] for v in params["body_vertices"]]
        base, tip = params.get("base_link", "base_link"), params.get("tip_link", "end_effector")
        by_child = {}
        for j in ET.fromstring(urdf_xml).findall("joint"):
            o = j.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            ax = j.find("axis")
            axis = [float(v) for v in (ax.get("xyz", "1 0 0") if ax is not None else "1 0 0").split()]
            by_child[j.find("child").get("link")] = (j.get("type"), j.find("parent").get("link"), xyz, rpy, axis)
        chain, link = [], tip
        while link != base:
            if link not in by_child:
                raise ValueError(f"no chain from {base} to {tip} in the URDF (stuck at {link})")
            chain.append(by_child[link])
            link = by_child[link][1]
        self.chain = list(reversed(chain))
        self.dof = sum(1 for j in self.chain if j[0] == "revolute")

    def arm_body(self, joints):
        """Every movable joint's origin, the end effector and the approach direction (the tip's
        +x), in the body frame."""
        R, p, points, i = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]], [0.0, 0.0, 0.0], [], 0
        for kind, _, xyz, rpy, axis in self.chain:
            p = add(p, mat_vec(R, xyz))
            R = _mat_mul(R, _rpy_matrix(*rpy))
            if kind == "revolute":
                points.append(p)
                R = _mat_mul(R, _axis_matrix(scale(axis, 1.0 / norm(axis)), joints[i]))
                i += 1
        return points, p, [R[0][0], R[1][0], R[2][0]]

    def end_effector(self, position, R, joints):
        _, ee, a = self.arm_body(joints)
        return add(position, mat_vec(R, ee)), mat_vec(R, a)

    def hull_world(self, position, R, joints):
        """Vertices of the full robot polyhedron (body vertices, every joint, end-effector), rotated by R."""
        points, ee, _ = self.arm_body(joints)
        return [add(position, mat_vec(R, v)) for v in self.body_vertices + points + [ee]]


def ros_robot(robot_param="/planning/robot"):
    """The Robot of a running stack: robot_param's body and robot_description's arm."""
    import rospy
    return Robot(rospy.get_param(robot_param), rospy.get_param("/robot_description"))


class Box:
    """A solid box [min, max], rotated by yaw about its vertical centre axis (scenario schema)."""

    def __init__(self, spec):
        lo, hi = [float(v) for v in spec["min"]], [float(v) for v in spec["max"]]
        self.centre = scale(add(lo, hi), 0.5)
        self.half = scale(sub(hi, lo), 0.5)
        yaw = float(spec.get("yaw", 0.0))
        c, s = math.cos(yaw), math.sin(yaw)
        self.axes = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]
        self.vertices = []
        for sx in (-1, 1):
            for sy in (-1, 1):
                for sz in (-1, 1):
                    v = self.centre
                    for k, sg in enumerate((sx, sy, sz)):
                        v = add(v, scale(self.axes[k], sg * self.half[k]))
                    self.vertices.append(v)
        self.radius = norm(self.half)


def hull_box_overlap(points, box):
    """Penetration (m) of the convex hull of `points` into `box`: > 0 when they overlap (the
    smallest overlap over the separating-axis candidates), else minus the largest gap found,
    a lower bound of their distance (<= 0: disjoint or just touching). Exact as a contact test
    for convex polyhedra: the candidate axes (every plane through three hull points, every hull
    point pair crossed with every box axis, the box axes) include all face normals and edge crosses."""
    c = scale(points[0], 0.0)
    for p in points:
        c = add(c, scale(p, 1.0 / len(points)))
    reach = max(norm(sub(p, c)) for p in points)
    far = norm(sub(c, box.centre)) - reach - box.radius
    if far > 0.5:
        return -far
    axes = list(box.axes)
    n = len(points)
    for i in range(n):
        for j in range(i + 1, n):
            e = sub(points[j], points[i])
            for a in box.axes:
                axes.append(cross(e, a))
            for k in range(j + 1, n):
                axes.append(cross(e, sub(points[k], points[i])))
    least_overlap = float("inf")
    for a in axes:
        length = norm(a)
        if length < 1e-9:
            continue
        a = scale(a, 1.0 / length)
        ph = [dot(a, p) for p in points]
        pb = [dot(a, v) for v in box.vertices]
        least_overlap = min(least_overlap, min(max(ph), max(pb)) - max(min(ph), min(pb)))
    return least_overlap


def angle_deg(a, b):
    na, nb = norm(a), norm(b)
    if na < 1e-12 or nb < 1e-12:
        return 180.0
    return math.degrees(math.acos(max(-1.0, min(1.0, dot(a, b) / (na * nb)))))


def load_scenario(path):
    with open(path) as f:
        sc = yaml.safe_load(f)
    if not isinstance(sc, dict) or "goal" not in sc or "ee_position" not in sc["goal"]:
        raise ValueError(f"{path}: no goal.ee_position")
    return sc


def scenario_boxes(sc):
    return [Box(b) for b in (sc.get("map", {}) or {}).get("boxes", []) or []]


# ---------------------------------------------------------------- ROS side


class RobotWatcher:
    """Keeps the latest odometry + joint state and derives the end-effector pose and hull."""

    def __init__(self, robot, joint_names, odom_topic, joints_topic, boxes=(), on_sample=None):
        import rospy
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import JointState
        self.robot, self.joint_names, self.boxes = robot, list(joint_names), list(boxes)
        self.lock = threading.Lock()
        self.position = self.R = self.joints = None
        self.stamp = None
        self.max_penetration = -float("inf")  # over every odometry sample (m)
        self.worst = None
        self.samples = 0
        self.on_sample = on_sample
        self._subs = [rospy.Subscriber(odom_topic, Odometry, self._odom, queue_size=50),
                      rospy.Subscriber(joints_topic, JointState, self._joints, queue_size=50)]

    def _joints(self, msg):
        try:
            q = [msg.position[msg.name.index(n)] for n in self.joint_names]
        except (ValueError, IndexError):
            return
        with self.lock:
            self.joints = q

    def _odom(self, msg):
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        with self.lock:
            self.position = [p.x, p.y, p.z]
            self.R = quat_to_matrix(o.x, o.y, o.z, o.w)
            self.stamp = msg.header.stamp
            joints = self.joints
        if joints is None:
            return
        if self.boxes:
            hull = self.robot.hull_world(self.position, self.R, joints)
            for i, b in enumerate(self.boxes):
                d = hull_box_overlap(hull, b)
                if d > self.max_penetration:
                    self.max_penetration, self.worst = d, (i, self.stamp.to_sec(), [round(v, 3) for v in self.position])
        self.samples += 1

    def ready(self):
        with self.lock:
            return self.position is not None and self.joints is not None

    def end_effector(self):
        with self.lock:
            return self.robot.end_effector(self.position, self.R, self.joints)


def goal_message(sc, envelope):
    from am_msgs.msg import EeGoal
    g = sc["goal"]
    msg = EeGoal()
    msg.header.frame_id = "map"
    msg.position.x, msg.position.y, msg.position.z = [float(v) for v in g["ee_position"]]
    msg.direction_mode = EeGoal.DIRECTION_NONE
    if "ee_direction" in g:
        msg.direction_mode = EeGoal.DIRECTION_FIXED
        msg.direction.x, msg.direction.y, msg.direction.z = [float(v) for v in g["ee_direction"]]
    elif "ee_direction_range" in g:
        msg.direction_mode = EeGoal.DIRECTION_RANGE
        lo, hi = g["ee_direction_range"]["min"], g["ee_direction_range"]["max"]
        msg.direction_min.x, msg.direction_min.y, msg.direction_min.z = [float(v) for v in lo]
        msg.direction_max.x, msg.direction_max.y, msg.direction_max.z = [float(v) for v in hi]
    msg.envelope = EeGoal.ENVELOPE_SPHERE if envelope == "sphere" else EeGoal.ENVELOPE_POLYHEDRON
    return msg


def wait_for(predicate, timeout, period=0.05):
    import rospy
    deadline = time.monotonic() + timeout
    while not rospy.is_shutdown() and time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(period)
    return predicate()


def state_mode(raw):
    """The `mode` field of a serialized mavros_msgs/State (Header, bool connected, armed, guided,
    manual_input, string mode, ...); mavros_msgs is not in Debian, so the bytes are read here."""
    import struct
    n = struct.unpack_from("<I", raw, 12)[0]  # header: seq, stamp (2 x uint32), frame_id
    at = 16 + n + 4                           # after frame_id and the four bools
    m = struct.unpack_from("<I", raw, at)[0]
    return raw[at + 4:at + 4 + m].decode("utf-8", "replace")


_offboard_seen = [False]


def wait_for_offboard(timeout, topic="/mavros/state"):
    """Waits until the FCU reports OFFBOARD on `topic`, as a pilot would before sending a goal:
    the bridge abandons a trajectory when a non-OFFBOARD state arrives, so a goal sent while
    the (simulated) FCU is still switching is planned but never flown. Once seen, later calls
    return at once. True when OFFBOARD was seen within the timeout."""
    import rospy
    if _offboard_seen[0]:
        return True
    mode = [""]

    def on_state(msg):
        try:
            mode[0] = state_mode(msg._buff)
        except Exception:  # noqa: BLE001 - a malformed message leaves the mode unknown
            mode[0] = "?"
    sub = rospy.Subscriber(topic, rospy.AnyMsg, on_state, queue_size=10)
    _offboard_seen[0] = wait_for(lambda: mode[0] == "OFFBOARD", timeout)
    sub.unregister()
    return _offboard_seen[0]


def plan(service, goal, timeout):
    """Calls the plan service once the FCU is in OFFBOARD (see wait_for_offboard), retrying
    while the stack is still coming up (NO_MAP, NO_STATE)."""
    import rospy
    from am_msgs.msg import PlanResult
    from am_msgs.srv import PlanToEePose
    deadline = time.monotonic() + timeout
    if not wait_for_offboard(timeout):
        rospy.logwarn("the FCU did not report OFFBOARD within %.0f s: sending the goal anyway", timeout)
    rospy.wait_for_service(service, timeout=max(1.0, timeout))
    call = rospy.ServiceProxy(service, PlanToEePose)
    while True:
        res = call(goal=goal, execute=True)
        if res.result.status not in (PlanResult.NO_MAP, PlanResult.NO_STATE) or time.monotonic() > deadline:
            return res
        rospy.loginfo("stack not ready (%s), retrying", res.result.reason)
        time.sleep(0.5)


def direction_error_deg(goal_msg, direction):
    """Error of the measured approach direction against the goal: angle (fixed), largest
    component excess (range, reported as an angle-free number in the same field), None (none)."""
    from am_msgs.msg import EeGoal
    if goal_msg.direction_mode == EeGoal.DIRECTION_FIXED:
        d = goal_msg.direction
        return angle_deg(direction, [d.x, d.y, d.z])
    if goal_msg.direction_mode == EeGoal.DIRECTION_RANGE:
        lo, hi = goal_msg.direction_min, goal_msg.direction_max
        excess = max(max(l - v, v - h, 0.0) for v, l, h in zip(direction, [lo.x, lo.y, lo.z], [hi.x, hi.y, hi.z]))
        return math.degrees(math.asin(min(1.0, excess)))
    return None


def fly(args):
    import rospy
    sc = load_scenario(args.scenario)
    rospy.init_node("send_scenario_goal", anonymous=True)
    if not wait_for(lambda: rospy.has_param(args.robot_param) and rospy.has_param("/robot_description"), args.timeout):
        print(f"no {args.robot_param} / robot_description within {args.timeout} s: is the stack up?")
        return 1
    robot = ros_robot(args.robot_param)
    joint_names = rospy.get_param(args.joint_names_param, ["joint1", "joint2"])
    watcher = RobotWatcher(robot, joint_names, args.odom_topic, args.joints_topic, scenario_boxes(sc))
    if not wait_for(watcher.ready, args.timeout):
        print(f"no odometry on {args.odom_topic} / joint states on {args.joints_topic} within {args.timeout} s")
        return 1
    goal = goal_message(sc, args.envelope)
    gp = [goal.position.x, goal.position.y, goal.position.z]
    res = plan(args.service, goal, args.timeout)
    r = res.result
    name = sc.get("name", args.scenario)
    if r.status != r.SUCCESS:
        print(f"{name}: plan FAILED, status {r.status}: {r.reason}")
        return 1
    T = r.stats.arrival_time_s
    print(f"{name}: planned in {r.stats.total_time_ms:.1f} ms (corridor {r.stats.corridor_time_ms:.1f} ms, "
          f"NLP {r.stats.nlp_time_ms:.1f} ms, {r.stats.segments} segments), arrival time T = {T:.2f} s, "
          f"multirotor path {r.stats.path_length_m:.2f} m, min clearance {r.stats.min_clearance_m:.3f} m")
    if not args.wait:
        return 0
    start = res.trajectory.header.stamp
    end = start + rospy.Duration(T + args.settle_time)
    arrival = None  # first time (s after start) from which the ee stayed within tolerance
    window = []     # (time, ee) over the last 0.5 s, to tell when the ee has settled
    while not rospy.is_shutdown() and rospy.Time.now() < end:
        now = rospy.Time.now()
        ee, _ = watcher.end_effector()
        if norm(sub(ee, gp)) <= args.tolerance:
            if arrival is None:
                arrival = (now - start).to_sec()
        else:
            arrival = None
        window = [(t, p) for t, p in window if (now - t).to_sec() <= 0.5] + [(now, ee)]
        settled = (window[-1][0] - window[0][0]).to_sec() >= 0.45 and \
            max(norm(sub(p, ee)) for _, p in window) <= 0.002
        if arrival is not None and settled and now > start + rospy.Duration(T):
            break  # past T, within tolerance and still: judge now
        time.sleep(0.02)
    settle_t = (rospy.Time.now() - start).to_sec()
    ee, direction = watcher.end_effector()
    err = norm(sub(ee, gp))
    derr = direction_error_deg(goal, direction)
    dtext = "n/a (position-only goal)" if derr is None else f"{derr:.2f} deg"
    print(f"{name}: measured arrival (ee within {100 * args.tolerance:.0f} cm) at "
          f"{'never' if arrival is None else f'{arrival:.2f} s'} after start, settled at {settle_t:.2f} s; final ee position "
          f"[{ee[0]:.3f}, {ee[1]:.3f}, {ee[2]:.3f}], error {100 * err:.1f} cm; direction error {dtext}")
    if watcher.boxes:
        print(f"{name}: robot hull vs obstacle boxes over {watcher.samples} odometry samples: "
              + (f"no contact, clearance >= {-100 * watcher.max_penetration:.1f} cm" if watcher.max_penetration <= 0
                 else f"CONTACT, penetration {100 * watcher.max_penetration:.1f} cm"))
    ok = err <= args.tolerance and (derr is None or derr <= args.direction_tolerance) and watcher.max_penetration <= 0
    print(f"{name}: {'SUCCESS' if ok else 'FAILURE'}")
    return 0 if ok else 1


def main(argv=None):
    import rospy
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", required=True, help="scenario YAML (config/scenarios/<name>.yaml)")
    ap.add_argument("--service", default="/planning/plan_to_ee_pose")
    ap.add_argument("--envelope", default="polyhedron", choices=["polyhedron", "sphere"])
    ap.add_argument("--wait", action="store_true", help="watch the flight and judge the end-effector")
    ap.add_argument("--timeout", type=float, default=30.0, help="s, for the stack to come up")
    ap.add_argument("--settle-time", type=float, default=5.0, help="s after T by which the ee must be in tolerance")
    ap.add_argument("--tolerance", type=float, default=0.05, help="m, end-effector position")
    ap.add_argument("--direction-tolerance", type=float, default=5.0, help="deg, approach direction")
    ap.add_argument("--odom-topic", default="/mavros/local_position/odom")
    ap.add_argument("--joints-topic", default="/dynamixel_workbench/joint_states")
    ap.add_argument("--robot-param", default="/planning/robot")
    ap.add_argument("--joint-names-param", default="/planning/joint_names")
    args = ap.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    try:
        return fly(args)
    except (OSError, ValueError, KeyError, yaml.YAMLError) as e:
        print(f"send_scenario_goal: {e}")
        return 2
    except rospy.ROSException as e:
        print(f"send_scenario_goal: {e}")
        return 1


if __name__ == "__main__":
    sys.exit(main())
