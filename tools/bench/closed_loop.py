#!/usr/bin/python3
"""Closed-loop evidence: flies scenarios through the real nodelets and the simulator
(am_bringup headless.launch on a private ROS master) and records, per scenario, the planned
end-effector path (the published trajectory evaluated here), the flown one (odometry + joint
states through the arm's forward kinematics), the tracking error over time, the final
end-effector position and direction errors, and the bridge's setpoint rate and longest gap.

    closed_loop.py --out BENCH_OUT [--scenarios s1,s2a]     (needs a sourced devel/setup.bash)

Writes BENCH_OUT/closed_loop.json ({s1: CL, s2a: CL}, see docs/RESULTS.md's schema) and
BENCH_OUT/data/closed_loop_<scenario>.json (the time series for the figure).
"""
import argparse
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

G = 9.81


def attitude(acc, yaw):
    """R_W_B from differential flatness (REFERENCE.md section 2)."""
    zb = acc + np.array([0.0, 0.0, G])
    zb /= np.linalg.norm(zb)
    xc = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    yb = np.cross(zb, xc)
    yb /= np.linalg.norm(yb)
    return np.c_[np.cross(yb, zb), yb, zb]


class PlannedTrajectory:
    """Evaluates an am_msgs/CoupledTrajectory (monomial coefficients, segment-major)."""

    def __init__(self, msg):
        self.d = list(msg.durations)
        self.pd, self.yd, self.jd = msg.position_degree, msg.yaw_degree, msg.joint_degree
        self.pc = np.array(msg.position_coeffs).reshape(len(self.d), 3, self.pd + 1)
        self.yc = np.array(msg.yaw_coeffs).reshape(len(self.d), 1, self.yd + 1)
        self.jc = np.array(msg.joint_coeffs).reshape(len(self.d), 2, self.jd + 1)
        self.T = sum(self.d)

    def _locate(self, t):
        t = min(max(t, 0.0), self.T)
        for i, di in enumerate(self.d):
            if t <= di or i == len(self.d) - 1:
                return i, min(t, di)
            t -= di

    @staticmethod
    def _eval(c, tau, deriv=0):
        out = np.zeros(c.shape[0])
        for k in range(deriv, c.shape[1]):
            out += c[:, k] * math.factorial(k) / math.factorial(k - deriv) * tau ** (k - deriv)
        return out

    def state(self, t):
        i, tau = self._locate(t)
        x = self._eval(self.pc[i], tau)
        a = self._eval(self.pc[i], tau, 2)
        yaw = self._eval(self.yc[i], tau)[0]
        q = self._eval(self.jc[i], tau)
        return x, attitude(a, yaw), q


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    p = s.getsockname()[1]
    s.close()
    return p


def start_private_stack(launch_args, log_path):
    """roslaunch am_bringup headless.launch <launch_args> on a private ROS master (a free port,
    set as this process's ROS_MASTER_URI); returns (process, log file) once the master is up,
    raises RuntimeError (after cleaning up) when it does not come up within 30 s."""
    import rosgraph
    port = free_port()
    os.environ["ROS_MASTER_URI"] = f"http://localhost:{port}"
    log = open(log_path, "w")
    launch = subprocess.Popen(["roslaunch", "-p", str(port), "am_bringup", "headless.launch"] + list(launch_args),
                              stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.monotonic() + 30
    while not rosgraph.is_master_online():
        if time.monotonic() > deadline or launch.poll() is not None:
            stop_private_stack(launch, log)
            raise RuntimeError("ROS master did not come up")
        time.sleep(0.2)
    return launch, log


def stop_private_stack(launch, log):
    """Shuts this process's rospy node down and the launch (SIGINT, then SIGKILL after 15 s)."""
    try:
        import rospy
        rospy.signal_shutdown("flight done")
    except Exception:  # noqa: BLE001 - best effort
        pass
    if launch.poll() is None:
        os.killpg(launch.pid, signal.SIGINT)
        try:
            launch.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
            launch.wait()
    log.close()


def fly(scenario, scenario_file, envelope, log_dir, sg):
    """One flight; returns (CL dict, recording dict)."""
    import rospy
    from am_msgs.msg import CoupledTrajectory

    try:
        launch, log = start_private_stack([f"scenario:={scenario}"], Path(log_dir) / f"closed_loop_{scenario}_launch.log")
    except RuntimeError as e:
        return {"status": "failure", "reason": str(e)}, None
    try:
        rospy.init_node("bench_closed_loop", anonymous=True, disable_signals=True)
        sc = sg.load_scenario(scenario_file)
        deadline = time.monotonic() + 30
        while not rospy.has_param("/planning/robot"):
            if time.monotonic() > deadline:
                return {"status": "failure", "reason": "no /planning/robot parameters"}, None
            time.sleep(0.2)
        robot = sg.ros_robot("/planning/robot")
        joint_names = rospy.get_param("/planning/joint_names", ["joint1", "joint2"])
        watcher = sg.RobotWatcher(robot, joint_names, "/mavros/local_position/odom", "/dynamixel_workbench/joint_states",
                                  sg.scenario_boxes(sc))
        lock = threading.Lock()
        setpoints = {"raw": [], "pose": []}
        trajectories = []

        def on_setpoint(kind):
            def cb(_msg):
                with lock:
                    setpoints[kind].append(time.monotonic())
            return cb
        subs = [rospy.Subscriber("/mavros/setpoint_raw/local", rospy.AnyMsg, on_setpoint("raw"), queue_size=100),
                rospy.Subscriber("/mavros/setpoint_position/local", rospy.AnyMsg, on_setpoint("pose"), queue_size=100),
                rospy.Subscriber("/planning/trajectory", CoupledTrajectory, trajectories.append, queue_size=5)]
        if not sg.wait_for(watcher.ready, 30):
            return {"status": "failure", "reason": "no odometry / joint states within 30 s"}, None
        # As a pilot would: send the goal once the (simulated) FCU is in OFFBOARD.
        if not sg.wait_for_offboard(30):
            return {"status": "failure", "reason": "FCU not in OFFBOARD within 30 s"}, None
        goal = sg.goal_message(sc, envelope)
        gp = np.array([goal.position.x, goal.position.y, goal.position.z])
        res = sg.plan("/planning/plan_to_ee_pose", goal, 30)
        r = res.result
        if r.status != r.SUCCESS:
            return {"status": "plan_failed", "reason": f"status {r.status}: {r.reason}"}, None
        traj_msg = res.trajectory
        planned = PlannedTrajectory(traj_msg)
        start = traj_msg.header.stamp
        T = planned.T
        flown, window = [], []
        mono_start = None
        end = start + rospy.Duration(T + 5.0)
        while rospy.Time.now() < end:
            now = rospy.Time.now()
            t = (now - start).to_sec()
            ee, _ = watcher.end_effector()
            if t >= 0:
                if mono_start is None:
                    mono_start = time.monotonic() - t
                flown.append([t] + list(ee))
            window = [(tt, p) for tt, p in window if t - tt <= 0.5] + [(t, ee)]
            settled = window[-1][0] - window[0][0] >= 0.45 and max(np.linalg.norm(np.array(p) - ee) for _, p in window) <= 0.002
            if t > T and settled:
                break
            time.sleep(0.02)
        ee, direction = watcher.end_effector()
        derr = sg.direction_error_deg(goal, direction)
        with lock:
            kind = "raw" if len(setpoints["raw"]) >= len(setpoints["pose"]) else "pose"
            stamps = [s - mono_start for s in setpoints[kind] if mono_start is not None and 0 <= s - mono_start <= T]
        for s in subs:
            s.unregister()
        gaps = np.diff(stamps) if len(stamps) > 1 else np.array([])
        pl = []
        for k in range(int(math.ceil(T / 0.04)) + 1):
            t = min(T, 0.04 * k)
            x, R, q = planned.state(t)
            e, _ = robot.end_effector(list(x), R.tolist(), list(q))
            pl.append([t] + list(e))
        errs = []
        for row in flown:
            x, R, q = planned.state(row[0])
            e, _ = robot.end_effector(list(x), R.tolist(), list(q))
            errs.append([row[0], float(np.linalg.norm(np.array(row[1:]) - np.array(e)))])
        plp = np.array([row[1:] for row in pl])
        for e, row in zip(errs, flown):  # distance to the planned path, whatever the time
            e.append(float(np.min(np.linalg.norm(plp - np.array(row[1:]), axis=1))))
        err = np.array([e[1] for e in errs]) if errs else np.array([math.nan])
        dev = np.array([e[2] for e in errs]) if errs else np.array([math.nan])
        final_err = float(np.linalg.norm(np.array(ee) - gp))
        ok = final_err <= 0.05 and (derr is None or derr <= 5.0) and watcher.max_penetration <= 0
        cl = {"status": "success" if ok else "failure",
              "reason": "" if ok else "final end-effector error above 5 cm / 5 deg, or hull contact",
              "plan_ms": r.stats.total_time_ms, "T": T, "ee_error_m": final_err,
              "direction_error_deg": derr, "tracking_error_max_m": float(np.max(err)),
              "tracking_error_rms_m": float(np.sqrt(np.mean(err ** 2))),
              "path_deviation_max_m": float(np.max(dev)),
              "setpoint_topic": "/mavros/setpoint_raw/local" if kind == "raw" else "/mavros/setpoint_position/local",
              "setpoint_rate_hz": (len(stamps) - 1) / (stamps[-1] - stamps[0]) if len(stamps) > 1 else None,
              "setpoint_longest_gap_ms": 1e3 * float(np.max(gaps)) if len(gaps) else None,
              "min_box_clearance_m": -watcher.max_penetration, "odometry_samples": watcher.samples}
        rec = {"scenario": scenario, "T": T, "goal": gp.tolist(), "planned": pl,
               "flown": flown[::2], "tracking_error": errs[::2]}
        return cl, rec
    finally:
        stop_private_stack(launch, log)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenario", required=True, help="one scenario per process (rospy inits one node)")
    ap.add_argument("--config-dir", required=True)
    ap.add_argument("--envelope", default="polyhedron")
    a = ap.parse_args()
    repo = Path(__file__).resolve().parent.parent.parent
    sys.path.insert(0, str(repo / "am_bringup" / "scripts"))
    import send_scenario_goal as sg
    out = Path(a.out)
    (out / "data").mkdir(parents=True, exist_ok=True)
    (out / "logs").mkdir(parents=True, exist_ok=True)
    try:
        cl, rec = fly(a.scenario, f"{a.config_dir}/scenarios/{a.scenario}.yaml", a.envelope, out / "logs", sg)
    except Exception as e:  # noqa: BLE001 - recorded as the stage's result
        cl, rec = {"status": "failure", "reason": f"{type(e).__name__}: {e}"}, None
    with open(out / "data" / f"closed_loop_{a.scenario}.result.json", "w") as f:
        json.dump(cl, f)
    if rec:
        with open(out / "data" / f"closed_loop_{a.scenario}.json", "w") as f:
            json.dump(rec, f)
    print(f"{a.scenario}: {cl['status']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
