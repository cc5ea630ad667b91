#!/usr/bin/python3
"""Soak (issue 10 section 6): many consecutive goals through the whole headless stack (simulator
standing in for PX4 and the servos; mapping, planning and bridge nodelets in one manager) on the
S2 map, in accelerated simulated time.

    soak.py --out BENCH_OUT [--goals 300] [--seed 1] [--time-scale 8] [--scenario s2a]
            --config-dir DIR                                 (needs a sourced devel/setup.bash)

launches am_bringup headless.launch with time_scale:=K on a private ROS master (the simulator
drives /clock, one physics step of 10 ms simulated time per tick, ticking up to K times faster
than real time; every rate of the stack stays as configured in simulated time) and sends the
goals one after the other through planning/plan_to_ee_pose (execute), each once the previous
one has been flown and has settled: seeded random end-effector goals 0.5-1.5 m from the current
end-effector, clear of the boxes, cycling through the three direction modes (none, fixed: the
current approach direction turned by up to 0.15 rad in heading and 0.2 rad in elevation, range:
+-0.25 per component around such a direction), and every 10th goal deliberately infeasible
(cycling: the end-effector inside an obstacle box, outside the map, or an approach direction
straight up, which the pitch-pitch arm cannot reach at rest).

It records every odometry sample (with the latest joint state) and checks afterwards, with
am_flown_contact (the robot hull of the planner's model against the scenario's boxes, the exact
separating-axis test of the audit), that no flown sample touched an obstacle. Checks: exactly one
PlanResult on planning/result per goal, every success flown (the bridge reports its plan active
and holds at its end), final end-effector error <= 5 cm on successes (measured: odometry + joint
states through the forward kinematics), no infeasible goal succeeded, no contact, and the nodelet
manager's resident memory (VmRSS of /proc/<pid>/status) grows < 10 % from goal 50 (or the first
fifth of a short run) to the last goal. Writes BENCH_OUT/soak.json (see docs/RESULTS.md's schema).

Also a module: test/soak_test.py runs run_soak() on a stack rostest started.
"""
import argparse
import collections
import json
import math
import os
import random
import subprocess
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent / "am_bringup" / "scripts"))
import send_scenario_goal as sg  # noqa: E402  (geometry, robot kinematics, helpers)

MODES = ("none", "fixed", "range")
INFEASIBLE_KINDS = ("inside_obstacle", "outside_map", "unreachable_direction")
EE_TOLERANCE_M = 0.05
RSS_GROWTH_LIMIT = 0.10


def percentile(values, q):
    if not values:
        return None
    v = sorted(values)
    k = (len(v) - 1) * q
    lo, hi = int(math.floor(k)), int(math.ceil(k))
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def box_distance(box, p):
    """Distance (m) of point p from a (yawed) sg.Box, 0 inside."""
    d = sg.sub(p, box.centre)
    excess = [max(abs(sg.dot(box.axes[k], d)) - box.half[k], 0.0) for k in range(3)]
    return sg.norm(excess)


class GoalGenerator:
    """Seeded goals around the current end-effector (see the module docstring)."""

    def __init__(self, seed, boxes, bounds):
        self.rng = random.Random(seed)
        self.boxes = boxes
        lo, hi = bounds
        # The end-effector region: inside the map with room for the body (the hull reaches
        # about 0.6 m from the end-effector), at least 0.6 m from every box.
        self.lo = [lo[0] + 0.5, lo[1] + 0.5, max(lo[2] + 0.5, 0.4)]
        self.hi = [hi[0] - 0.5, hi[1] - 0.5, min(hi[2] - 0.8, 2.2)]
        self.bounds = bounds

    def free(self, p):
        return all(self.lo[k] <= p[k] <= self.hi[k] for k in range(3)) and \
            all(box_distance(b, p) >= 0.6 for b in self.boxes)

    def hop(self, ee):
        for _ in range(200):
            length = self.rng.uniform(0.5, 1.5)
            az, dz = self.rng.uniform(-math.pi, math.pi), self.rng.uniform(-0.5, 0.5)
            d = [math.cos(az), math.sin(az), dz]
            n = sg.norm(d)
            p = [ee[k] + length * d[k] / n for k in range(3)]
            if self.free(p):
                return p
        # Boxed in near an edge: towards the centre of the region.
        c = [(self.lo[k] + self.hi[k]) / 2 for k in range(3)]
        d = sg.sub(c, ee)
        n = sg.norm(d) or 1.0
        return [ee[k] + min(1.0, n) * d[k] / n for k in range(3)]

    def direction(self, current):
        """The current approach direction turned a little in heading and elevation."""
        heading = math.atan2(current[1], current[0]) + self.rng.uniform(-0.15, 0.15)
        elevation = math.asin(max(-1.0, min(1.0, current[2])))
        elevation = max(-1.2, min(0.5, elevation + self.rng.uniform(-0.2, 0.2)))
        return [math.cos(elevation) * math.cos(heading), math.cos(elevation) * math.sin(heading), math.sin(elevation)]

    def goal(self, i, ee, direction):
        """(EeGoal, mode, infeasible kind or None) of goal i (0-based)."""
        from am_msgs.msg import EeGoal
        g = EeGoal()
        g.header.frame_id = "map"
        g.envelope = EeGoal.ENVELOPE_POLYHEDRON
        mode = MODES[i % 3]
        kind = INFEASIBLE_KINDS[(i // 10) % 3] if i % 10 == 9 else None
        p = self.hop(ee)
        if kind == "inside_obstacle":
            p = list(self.rng.choice(self.boxes).centre)
        elif kind == "outside_map":
            p = [self.bounds[1][0] + 1.0, p[1], p[2]]
        d = self.direction(direction)
        if kind == "unreachable_direction":
            mode, d = "fixed", [0.0, 0.0, 1.0]
        g.position.x, g.position.y, g.position.z = p
        if mode == "none":
            g.direction_mode = EeGoal.DIRECTION_NONE
        elif mode == "fixed":
            g.direction_mode = EeGoal.DIRECTION_FIXED
            g.direction.x, g.direction.y, g.direction.z = d
        else:
            g.direction_mode = EeGoal.DIRECTION_RANGE
            lo = [max(-1.0, c - 0.25) for c in d]
            hi = [min(1.0, c + 0.25) for c in d]
            g.direction_min.x, g.direction_min.y, g.direction_min.z = lo
            g.direction_max.x, g.direction_max.y, g.direction_max.z = hi
        return g, mode, kind


class Recorder(sg.RobotWatcher):
    """The robot watcher (latest odometry + joint state, end-effector) that also keeps every
    odometry sample with the joint state then, labelled with the current goal (the hull is
    checked afterwards, in C++), and counts the PlanResults per goal id and the bridge's plan."""

    def __init__(self, robot, joint_names):
        import rospy
        from am_msgs.msg import PlanResult
        from std_msgs.msg import UInt32
        self.goal = -1
        self.recorded = []  # (goal, t, x, y, z, qx, qy, qz, qw, theta1, theta2)
        self.results = collections.Counter()  # goal_id -> PlanResults seen on planning/result
        self.active_plan = 0
        super().__init__(robot, joint_names, "/mavros/local_position/odom", "/dynamixel_workbench/joint_states")
        self._subs += [rospy.Subscriber("/planning/result", PlanResult, self._result, queue_size=200),
                       rospy.Subscriber("/bridge/active_plan", UInt32, self._plan, queue_size=10)]

    def _odom(self, msg):
        super()._odom(msg)
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        with self.lock:
            if self.joints is not None:
                self.recorded.append((self.goal, msg.header.stamp.to_sec(), p.x, p.y, p.z, o.x, o.y, o.z, o.w,
                                     self.joints[0], self.joints[1]))

    def _result(self, msg):
        with self.lock:
            self.results[msg.goal_id] += 1

    def _plan(self, msg):
        with self.lock:
            self.active_plan = msg.data

    def close(self):
        for s in self._subs:
            s.unregister()


def vm_rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return None


def manager_pid(node="/am_manager"):
    import xmlrpc.client
    import rosgraph
    master = rosgraph.Master("/soak")
    return xmlrpc.client.ServerProxy(master.lookupNode(node)).getPid("/soak")[2]


def wait_settled(rec, start, T, settle_max):
    """Waits (simulated time) until past T the end-effector moved < 2 mm over 0.5 s, at most
    settle_max s after T; returns the simulated seconds from start then."""
    import rospy
    window = []
    end = start + rospy.Duration(T + settle_max)
    while not rospy.is_shutdown() and rospy.Time.now() < end:
        now = rospy.Time.now()
        ee, _ = rec.end_effector()
        window = [(t, p) for t, p in window if (now - t).to_sec() <= 0.5] + [(now, ee)]
        if now > start + rospy.Duration(T) and (window[-1][0] - window[0][0]).to_sec() >= 0.45 and \
                max(sg.norm(sg.sub(p, ee)) for _, p in window) <= 0.002:
            break
        time.sleep(0.005)
    return (rospy.Time.now() - start).to_sec()


def contact_check(samples, scenario_file, data_dir):
    """am_flown_contact over the recorded samples (JSON dict)."""
    path = Path(data_dir) / "soak_samples.txt"
    with open(path, "w") as f:
        for s in samples:
            f.write(" ".join([str(s[0])] + [repr(v) for v in s[1:]]) + "\n")
    with open(path) as f:
        out = subprocess.run(["rosrun", "am_planning", "am_flown_contact", "--scenario", scenario_file],
                             stdin=f, capture_output=True, text=True, timeout=600)
    if out.returncode != 0:
        raise RuntimeError(f"am_flown_contact failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def run_soak(goals, seed, scenario_file, data_dir, log=print, settle_max=5.0, check_rss=True):
    """Sends `goals` goals to the running stack (rospy node initialised) and returns the soak
    dict: the checks' figures and "failures" (empty when every check passed). check_rss=False:
    the manager's RSS is measured but not judged (a few goals cannot tell a leak from the
    allocator's +-2 MB)."""
    import rospy
    from am_msgs.msg import PlanResult
    from am_msgs.srv import PlanToEePose
    sc = sg.load_scenario(scenario_file)
    boxes = sg.scenario_boxes(sc)
    b = sc["map"]["bounds"]
    gen = GoalGenerator(seed, boxes, ([float(v) for v in b["min"]], [float(v) for v in b["max"]]))
    deadline = time.monotonic() + 60
    while not rospy.has_param("/planning/robot"):
        if time.monotonic() > deadline:
            raise RuntimeError("no /planning/robot parameters within 60 s")
        time.sleep(0.2)
    robot = sg.ros_robot("/planning/robot")
    rec = Recorder(robot, rospy.get_param("/planning/joint_names", ["joint1", "joint2"]))
    if not sg.wait_for(rec.ready, 60):
        raise RuntimeError("no odometry / joint states within 60 s")
    if not sg.wait_for_offboard(60):
        raise RuntimeError("the simulated FCU did not report OFFBOARD within 60 s")
    # The map is up once the mapping nodelet has published its (latched) occupied cells.
    from visualization_msgs.msg import MarkerArray
    rospy.wait_for_message("/mapping/occupied_cells", MarkerArray, timeout=60)
    rospy.wait_for_service("/planning/plan_to_ee_pose", timeout=60)
    call = rospy.ServiceProxy("/planning/plan_to_ee_pose", PlanToEePose, persistent=True)
    pid = manager_pid()
    rss_from_goal = min(50, max(1, goals // 5))
    rss = {}
    per_goal = []
    wall0, sim0 = time.monotonic(), rospy.Time.now().to_sec()
    for i in range(goals):
        ee, direction = rec.end_effector()
        goal, mode, kind = gen.goal(i, ee, direction)
        with rec.lock:
            rec.goal = i
        t_send = time.monotonic()
        res = call(goal=goal, execute=True)
        r = res.result
        g = {"goal": i, "goal_id": r.goal_id, "mode": mode, "infeasible": kind, "status": r.status,
             "reason": r.reason[:160], "plan_ms": r.stats.total_time_ms,
             "position": [round(goal.position.x, 3), round(goal.position.y, 3), round(goal.position.z, 3)],
             "start_ee": [round(v, 3) for v in ee]}
        if mode == "fixed":
            g["direction"] = [round(goal.direction.x, 4), round(goal.direction.y, 4), round(goal.direction.z, 4)]
        elif mode == "range":
            g["direction_min"] = [round(v, 4) for v in (goal.direction_min.x, goal.direction_min.y, goal.direction_min.z)]
            g["direction_max"] = [round(v, 4) for v in (goal.direction_max.x, goal.direction_max.y, goal.direction_max.z)]
        if r.status == PlanResult.SUCCESS:
            T = r.stats.arrival_time_s
            start = res.trajectory.header.stamp
            pid_plan = res.trajectory.plan_id
            g["T"] = T
            g["settled_s"] = wait_settled(rec, start, T, settle_max)
            ee, d = rec.end_effector()
            g["ee_error_m"] = sg.norm(sg.sub(ee, [goal.position.x, goal.position.y, goal.position.z]))
            g["direction_error_deg"] = sg.direction_error_deg(goal, d)
            with rec.lock:
                g["flown"] = rec.active_plan == pid_plan
        g["wall_s"] = time.monotonic() - t_send
        g["rss_kb"] = rss[i + 1] = vm_rss_kb(pid)  # after goal i + 1 (1-based) was answered and flown
        per_goal.append(g)
        if (i + 1) % 25 == 0 or i + 1 == goals:
            ok = sum(1 for x in per_goal if x["status"] == PlanResult.SUCCESS)
            log(f"soak: {i + 1}/{goals} goals, {ok} succeeded, {time.monotonic() - wall0:.0f} s wall, "
                f"RSS {rss.get(i + 1)} kB")
    wall_s, sim_s = time.monotonic() - wall0, rospy.Time.now().to_sec() - sim0
    with rec.lock:
        rec.goal = goals  # samples after the last goal settled
    ids = [g["goal_id"] for g in per_goal]
    sg.wait_for(lambda: all(rec.results[gid] >= 1 for gid in ids), 5.0)
    time.sleep(0.5)  # a duplicate would arrive right behind
    with rec.lock:
        results = dict(rec.results)
        samples = list(rec.recorded)
    rec.close()
    call.close()
    contact = contact_check(samples, scenario_file, data_dir)
    return summarize(per_goal, results, contact, rss, rss_from_goal, wall_s, sim_s, seed, check_rss)


def summarize(per_goal, results, contact, rss, rss_from_goal, wall_s, sim_s, seed, check_rss=True):
    from am_msgs.msg import PlanResult
    goals = len(per_goal)
    ids = [g["goal_id"] for g in per_goal]
    missing = [g["goal"] for g in per_goal if results.get(g["goal_id"], 0) == 0]
    duplicated = [g["goal"] for g in per_goal if results.get(g["goal_id"], 0) > 1]
    unknown = sorted(k for k in results if k not in set(ids))
    feasible = [g for g in per_goal if g["infeasible"] is None]
    infeasible = [g for g in per_goal if g["infeasible"] is not None]
    succ = [g for g in per_goal if g["status"] == PlanResult.SUCCESS]
    errs = [g["ee_error_m"] for g in succ]
    derrs = [g["direction_error_deg"] for g in succ if g["direction_error_deg"] is not None]
    by_mode = {}
    for m in MODES:
        f = [g for g in feasible if g["mode"] == m]
        by_mode[m] = {"sent": len(f), "succeeded": sum(1 for g in f if g["status"] == PlanResult.SUCCESS)}
    by_kind = {}
    for k in INFEASIBLE_KINDS:
        f = [g for g in infeasible if g["infeasible"] == k]
        by_kind[k] = {"sent": len(f), "refused": sum(1 for g in f if g["status"] != PlanResult.SUCCESS),
                      "statuses": sorted({g["status"] for g in f})}
    statuses = collections.Counter(g["status"] for g in per_goal)
    feasible_failures = collections.Counter(g["reason"].split(":")[0][:60] for g in feasible
                                            if g["status"] != PlanResult.SUCCESS)
    rss_a, rss_b = rss.get(rss_from_goal), rss.get(goals)
    growth = (rss_b - rss_a) / rss_a if rss_a and rss_b else None
    # A leak grows steadily; allocator noise goes up and down: the least-squares slope over the
    # goals from rss_from_goal on, and the largest value, tell them apart.
    xs = [k for k in sorted(rss) if k >= rss_from_goal and rss[k]]
    slope = None
    if len(xs) >= 2:
        mx, my = sum(xs) / len(xs), sum(rss[k] for k in xs) / len(xs)
        sxx = sum((k - mx) ** 2 for k in xs)
        slope = sum((k - mx) * (rss[k] - my) for k in xs) / sxx if sxx > 0 else None
    per_goal_sep = contact.get("per_goal", {})
    touched = sorted(int(k) for k, v in per_goal_sep.items() if v is not None and v <= 0.0)
    failures = []
    if missing or duplicated or unknown:
        failures.append(f"results: {len(missing)} goals without, {len(duplicated)} with more than one, "
                        f"{len(unknown)} unexpected goal ids")
    not_flown = [g["goal"] for g in succ if not g.get("flown")]
    if not_flown:
        failures.append(f"{len(not_flown)} successes not flown (bridge plan): goals {not_flown[:10]}")
    over = [g["goal"] for g in succ if g["ee_error_m"] > EE_TOLERANCE_M]
    if over:
        failures.append(f"{len(over)} successes ended > {100 * EE_TOLERANCE_M:.0f} cm from the goal: {over[:10]}")
    wrong = [g["goal"] for g in infeasible if g["status"] == PlanResult.SUCCESS]
    if wrong:
        failures.append(f"{len(wrong)} infeasible goals succeeded: {wrong[:10]}")
    if contact.get("contact_samples", 0) > 0 or contact.get("nonfinite", 0) > 0:
        failures.append(f"contact: {contact.get('contact_samples')} samples touched a box (goals {touched[:10]}), "
                        f"{contact.get('nonfinite')} non-finite samples")
    if check_rss and (growth is None or growth >= RSS_GROWTH_LIMIT):
        failures.append(f"manager RSS grew {growth} from goal {rss_from_goal} to goal {goals} (limit 10 %)")
    if not succ:
        failures.append("no goal succeeded")
    return {
        "status": "pass" if not failures else "fail", "failures": failures,
        "goals": goals, "seed": seed, "succeeded": len(succ),
        "feasible": {"sent": len(feasible), "succeeded": sum(1 for g in feasible if g["status"] == PlanResult.SUCCESS),
                     "failure_reasons": dict(feasible_failures)},
        "by_mode": by_mode, "infeasible": by_kind, "statuses": {str(k): v for k, v in sorted(statuses.items())},
        "results": {"exactly_one_per_goal": not (missing or duplicated or unknown), "missing": len(missing),
                    "duplicated": len(duplicated), "unexpected_ids": unknown[:10]},
        "flown": len(succ) - len(not_flown),
        "ee_error_m": {"median": percentile(errs, 0.5), "p95": percentile(errs, 0.95), "max": max(errs) if errs else None,
                       "over_tolerance": len(over), "tolerance": EE_TOLERANCE_M},
        "direction_error_deg": {"median": percentile(derrs, 0.5), "max": max(derrs) if derrs else None},
        "plan_ms": {"median": percentile([g["plan_ms"] for g in succ], 0.5),
                    "p95": percentile([g["plan_ms"] for g in succ], 0.95)},
        "T_s": {"median": percentile([g["T"] for g in succ], 0.5), "max": max((g["T"] for g in succ), default=None)},
        "contact": {"samples": contact.get("samples"), "contact_samples": contact.get("contact_samples"),
                    "nonfinite": contact.get("nonfinite"), "min_separation_m": contact.get("min_separation_m"),
                    "where": contact.get("where"), "goals_touching": touched},
        "rss_kb": {"from_goal": rss_from_goal, "at_from": rss_a, "at_last": rss_b, "growth": growth,
                   "limit": RSS_GROWTH_LIMIT, "max_from": max((rss[k] for k in xs), default=None),
                   "slope_kb_per_goal": slope,
                   "series": {str(k): v for k, v in sorted(rss.items()) if k % 25 == 0 or k in (rss_from_goal, goals)}},
        "time": {"wall_s": wall_s, "simulated_s": sim_s, "speedup": sim_s / wall_s if wall_s > 0 else None},
        "per_goal": per_goal,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--config-dir", required=True)
    ap.add_argument("--goals", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-scale", type=float, default=8.0)
    ap.add_argument("--scenario", default="s2a")
    a = ap.parse_args()
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from closed_loop import start_private_stack, stop_private_stack
    import rospy
    out = Path(a.out)
    for d in ("data", "logs"):
        (out / d).mkdir(parents=True, exist_ok=True)
    scenario_file = f"{a.config_dir}/scenarios/{a.scenario}.yaml"
    try:
        # planning's state_timeout (0.5 s) guards against stalled state callbacks, a wall-clock
        # matter: scaled with the clock so that it tolerates the same scheduling delay as in
        # real time (0.5 s of simulated time is 62 ms of wall time at 8 x).
        launch, log = start_private_stack([f"scenario:={a.scenario}", f"time_scale:={a.time_scale}",
                                           f"planning_state_timeout:={0.5 * max(1.0, a.time_scale)}"],
                                          out / "logs" / "soak_launch.log")
    except RuntimeError as e:
        res = {"status": "fail", "failures": [str(e)]}
    else:
        try:
            import rosgraph
            master = rosgraph.Master("/bench_soak_setup")
            deadline = time.monotonic() + 60  # rospy reads /use_sim_time when the node starts
            while not (master.hasParam("/planning/robot") and master.hasParam("/use_sim_time")):
                if time.monotonic() > deadline:
                    raise RuntimeError("the launch set no /planning/robot or /use_sim_time within 60 s")
                time.sleep(0.2)
            rospy.init_node("bench_soak", anonymous=True, disable_signals=True)
            res = run_soak(a.goals, a.seed, scenario_file, out / "data", log=lambda s: print(s, file=sys.stderr))
        except Exception as e:  # noqa: BLE001 - recorded as the stage's result
            res = {"status": "fail", "failures": [f"{type(e).__name__}: {e}"]}
        finally:
            stop_private_stack(launch, log)
    res.update({"scenario": a.scenario, "time_scale": a.time_scale,
                "command": f"tools/bench/soak.py --goals {a.goals} --seed {a.seed} --time-scale {a.time_scale} "
                           f"--scenario {a.scenario}"})
    per_goal = res.pop("per_goal", None)
    if per_goal is not None:
        with open(out / "data" / "soak_goals.json", "w") as f:
            json.dump(per_goal, f)
    with open(out / "soak.json", "w") as f:
        json.dump(res, f, indent=1)
    print(f"soak: {res['status']}" + ("" if res["status"] == "pass" else f": {'; '.join(res['failures'])}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
