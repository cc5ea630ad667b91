#!/usr/bin/python3
"""Tests of the benchmark framework (run by tools/run_tests.sh; no timing assertions):
  - the renderer: a small set of stage results renders; every figure RESULTS.md references
    exists and is a PNG; results.json has the header and every stage key; a stage key the
    renderer does not know is rendered generically, with the stage's own figures; an absent
    key is skipped;
  - shape properties of short real runs of am_bench_planner: T rises and the weighted
    actuation cost falls along an l4 sweep; the l4 = 0 ablation row is refused with a reason
    while the others plan; more slalom walls give more corridor polyhedra.

    test_bench.py --ws .ws --xml .ws/build/test_results/bench/test_bench.xml
"""
import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
import traceback
import unittest
import xml.etree.ElementTree as ET
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import bench_figures  # noqa: E402
import perf_profile  # noqa: E402
import render  # noqa: E402
import speed_report  # noqa: E402

WS = None


def entry(T, ms, status="success", **kw):
    e = {"status": status, "reason": "ok" if status == "success" else "why", "weights": [10, 10, 10, 1], "runs": 3,
         "ms_corridor": 1.0, "ms_nlp": ms - 2, "ms_total": ms, "ms_total_p95": ms * 1.2, "T": T, "path_m": 3.0,
         "C_x": 0.2, "C_psi": 1e-7, "C_theta": 0.006, "J": None if T is None else 2 + T, "segments": 3, "polyhedra": 3, "iterations": 50,
         "min_clearance_m": 0.01, "ee_error_m": 1e-12, "direction_error_deg": None, "direction_range_excess": None}
    e.update(kw)
    return e


def write_small_bench(out, with_data=True):
    """A small, made-up set of stage results (and figure data for S1)."""
    out = Path(out)
    (out / "data").mkdir(parents=True, exist_ok=True)
    stages = {
        "table1": {"polyhedron": entry(9.0, 12.0), "sphere": entry(10.0, 10.0)},
        "table3": [entry(9.8, 20, weights=[10, 10, 10, 1]),
                   entry(5.1, 20, weights=[0, 10, 10, 1], C_x=4.7),
                   entry(9.8, 20, weights=[10, 0, 10, 1]),
                   entry(9.7, 20, weights=[10, 10, 0, 1], C_theta=0.1),
                   entry(None, 0.1, status="invalid_request", weights=[10, 10, 10, 0], C_x=None, C_psi=None,
                         C_theta=None, J=None)],
        "table4": [dict(entry(9.8, 20, C_x=0.2), l4=1.0), dict(entry(14.4, 20, C_x=0.03), l4=0.1)],
        "scaling": [{"gates": g, "polyhedra": 3 * g, "segments": 3 * g, "status": "success", "reason": "ok",
                     "ms_median": 10.0 * g * g, "ms_p95": 12.0 * g * g, "ms_nlp_median": 9.0 * g * g,
                     "ms_corridor_median": 1.0, "T": 10.0 + g, "runs": 3} for g in (1, 2, 6)],
        "replan": {"calls": 4, "ms_median": 10, "ms_p95": 40, "ms_max": 50, "replan_lead_time_s": 0.4,
                   "success_fraction": 1.0, "accepted_fraction": 1.0, "states_fraction_of_T": [0.1, 0.5],
                   "goal_moves_m": [[0, 0, 0], [0.1, 0, 0]], "failures": []},
        "families": [{"family": "slalom", "envelope": "polyhedron", "instances": 10, "success": 9},
                     {"family": "window", "envelope": "sphere", "instances": 10, "success": 7}],
    }
    for k, v in stages.items():
        json.dump(v, open(out / f"{k}.json", "w"))
    (out / "figures").mkdir(exist_ok=True)  # a stage's own figure, rendered under its key
    plt = bench_figures._plt()
    fig, ax = plt.subplots(figsize=(2, 2))
    ax.bar([0, 1], [9, 7])
    bench_figures.save(plt, fig, out / "figures" / "families_success.png")
    if with_data:
        cube = {"A": [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], "b": [2, 2, 2, 2, 2, 0.5]}
        hull = [[0.3, 0, 1], [-0.3, 0, 1], [0, 0.3, 1], [0, -0.3, 1], [0, 0, 0.9], [0.2, 0, 0.8], [0.4, 0, 0.9]]
        for env in ("polyhedron", "sphere"):
            geo = {"scenario": "s1", "envelope": env, "sphere_radius_m": 0.6,
                   "bounds": {"min": [-2, -2, -0.5], "max": [2, 2, 2]},
                   "boxes": [{"min": [0, -1, -0.6], "max": [0.5, 1, 1], "yaw": 0.3}], "corridor": [cube],
                   "path": [[-1, 0, 1], [1, 0, 1]],
                   "limits": {"v_max": [1.5] * 3, "a_max": [1] * 3, "yaw_rate_max": 0.1, "joint_rate_max": [0.2, 0.2],
                              "joint_min": [0.4, -1], "joint_max": [3.14, 1.57]},
                   "goal": [1.4, 0, 0.9],
                   "snapshots": [{"t": t, "position": [x, 0, 1], "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                                  "hull": [[h[0] + x, h[1], h[2]] for h in hull], "body_vertex_count": 4}
                                 for t, x in ((0, -1), (5, 1))]}
            json.dump(geo, open(out / "data" / f"s1_{env}.geometry.json", "w"))
            cols = "t,x,y,z,vx,vy,vz,ax,ay,az,yaw,yaw_rate,theta1,theta2,theta1_rate,theta2_rate,ee_x,ee_y,ee_z,ee_dx,ee_dy,ee_dz"
            with open(out / "data" / f"s1_{env}.csv", "w") as f:
                f.write(cols + "\n")
                for k in range(3):
                    x = -1 + k
                    f.write(",".join(str(v) for v in [2.5 * k, x, 0, 1, 0.4, 0, 0, 0, 0, 0, 0, 0, 0.6, -0.9, 0, 0,
                                                       x + 0.4, 0, 0.86, 1, 0, 0]) + "\n")
    return stages


def referenced_figures(md):
    return re.findall(r"!\[[^\]]*\]\(figures/([^)]+)\)", md)


class RendererTest(unittest.TestCase):
    def test_small_results_render_and_every_figure_exists(self):
        with tempfile.TemporaryDirectory() as tmp:
            stages = write_small_bench(Path(tmp) / "bench")
            docs = Path(tmp) / "docs"
            out = render.render(Path(tmp) / "bench", docs, 3, str(HERE.parent.parent))
            md = (docs / "RESULTS.md").read_text()
            res = json.load(open(docs / "results.json"))
            for k in ("commit", "date", "cpu", "runs", "figures", "reference"):
                self.assertIn(k, res)
            for k in stages:
                self.assertEqual(res[k], stages[k], k)
            figs = referenced_figures(md)
            self.assertIn("s1_scene.png", figs)
            self.assertIn("s1_profiles.png", figs)
            self.assertIn("table4_sweep.png", figs)
            self.assertIn("scaling.png", figs)
            self.assertIn("families_success.png", figs)  # copied from the stage's own figures
            self.assertEqual(sorted(figs), sorted(res["figures"]))
            self.assertEqual(sorted(figs), sorted(out["figures"]))
            for f in figs:
                p = docs / "figures" / f
                self.assertTrue(p.exists(), f)
                self.assertEqual(p.read_bytes()[:8], b"\x89PNG\r\n\x1a\n", f)
            self.assertIn("timings are medians of 3 runs".lower(), md.lower())
            self.assertIn("## families", md)          # unknown key: generic table
            self.assertIn("| slalom | polyhedron | 10 | 9 |", md)
            self.assertNotIn("Closed loop", md)        # absent key: skipped
            self.assertNotIn("Table II ", md)
            self.assertTrue(md.rstrip().splitlines()[0].startswith("# Results"))
            self.assertTrue(md.split("\n## ")[-1].startswith("Schema of results.json"))  # the last section

    def test_soak_section_and_progress_line(self):
        soak = {"status": "fail", "failures": ["1 successes ended > 5 cm from the goal: [4]"], "goals": 10, "seed": 1,
                "scenario": "s2a", "time_scale": 8.0, "command": "tools/bench/soak.py --goals 10", "succeeded": 8,
                "feasible": {"sent": 9, "succeeded": 8, "failure_reasons": {"no corridor": 1}},
                "by_mode": {"none": {"sent": 3, "succeeded": 3}, "fixed": {"sent": 3, "succeeded": 2},
                            "range": {"sent": 3, "succeeded": 3}},
                "infeasible": {"inside_obstacle": {"sent": 1, "refused": 1, "statuses": [3]}},
                "results": {"exactly_one_per_goal": True, "missing": 0, "duplicated": 0, "unexpected_ids": []},
                "flown": 8, "ee_error_m": {"median": 0.004, "p95": 0.02, "max": 0.07, "over_tolerance": 1, "tolerance": 0.05},
                "plan_ms": {"median": 7.0, "p95": 30.0}, "T_s": {"median": 4.8, "max": 6.1},
                "contact": {"samples": 3000, "contact_samples": 0, "min_separation_m": 0.44},
                "rss_kb": {"from_goal": 2, "at_from": 30000, "at_last": 31500, "growth": 0.05},
                "time": {"wall_s": 7.0, "simulated_s": 56.0, "speedup": 8.0}}
        md = render.section_soak(soak)
        self.assertIn("**fail**: 1 successes ended > 5 cm", md)
        self.assertIn("| feasible goals succeeded | 8 / 9 |", md)
        self.assertIn("30000 / 31500 (growth 5.00 %)", md)
        self.assertIn("| fixed | 3 | 2 |", md)
        self.assertIn("| inside_obstacle | 1 | 1 | 3 |", md)
        self.assertIn("| no corridor | 1 |", md)
        self.assertIn("56.0 s simulated in 7.00 s wall (8.00 x)", md)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "soak.json"
            path.write_text(json.dumps(soak))
            line = render.summary(path)
            self.assertTrue(line.startswith("fail: 8/10 goals succeeded, max EE error 0.0700 m, 0 contact samples"), line)
            path.write_text(json.dumps({"status": "fail", "failures": ["ROS master did not come up"]}))
            self.assertIn("ROS master did not come up", render.summary(path))
        self.assertIn("**fail**: ROS master did not come up",
                      render.section_soak({"status": "fail", "failures": ["ROS master did not come up"]}))

    def test_online_section_figures_and_progress_line(self):
        g = {"worlds": 2, "known_solved": 2, "succeeded": 1, "success_rate": 50.0, "t_ratio_median": 1.2}
        sensor = {"worlds": 2, "success_rate": 50.0, "contacts": 0, "committed_into_unknown": 0, "t_ratio_median": 1.2,
                  "replans_per_flight": 20.0, "replan_ms_p50": 12.0, "replan_ms_p95": 40.0, "insert_ms_p95": 25.0,
                  "sensor_ms_p95": 5.0, "known_solved": 2, "succeeded": 1, "outcomes": {"success": 1, "NO_PROGRESS": 1},
                  "by_heading": {"within_45deg": g, "beyond_45deg": g}, "by_family": {"random": g}}
        online = {"worlds": 2, "random_worlds": 2, "families_each": 0, "seed": 1, "threads": 2, "bubble_radius_m": 1.0,
                  "wall_s": 3.0, "camera": sensor, "lidar": dict(sensor, replan_ms_p95=60.0), "known_map": {"worlds": 2, "solved": 2}}
        snap = {"world": "random_1", "sensor": "camera", "bounds_min": [-2, -3, 0], "bounds_max": [2, 3, 2.5],
                "start": [0, 0, 1], "goal": [1, 1, 1], "boxes": [{"min": [0, 0, 0], "max": [0.5, 0.5, 1], "yaw": 0.3}],
                "snapshots": [{"t": 0.4, "position": [0, 0, 1], "occupied": [[0.1, 0.1, 0.5]], "known_free": [[0, 0, 1]],
                               "committed": [[0, 0, 1], [0.2, 0.2, 1]], "optimistic": [[0.2, 0.2, 1], [1, 1, 1]]}]}
        flights = [{"sensor": "camera", "world": "random_1", "success": False, "known_success": True,
                    "outcome": "NO_PROGRESS", "reason": "stalled", "heading_deg": 170.0, "replan_ms": [10.0, 30.0]},
                   {"sensor": "lidar", "world": "random_1", "success": True, "known_success": True,
                    "outcome": "success", "replan_ms": [12.0]}]
        with tempfile.TemporaryDirectory() as tmp:
            bench = Path(tmp) / "bench"
            (bench / "data").mkdir(parents=True)
            (bench / "online.json").write_text(json.dumps(online))
            (bench / "data" / "online_snapshot.json").write_text(json.dumps(snap))
            (bench / "data" / "online_flights.json").write_text(json.dumps(flights))
            scenes = [{"world": "s1", "sensor": "camera", "success": True, "outcome": "success", "arrival_s": 52.4,
                       "known_arrival_s": 9.1, "ee_error_m": 0.012, "replans": 80, "contact_samples": 0,
                       "committed_into_unknown": 0},
                      {"world": "recess", "sensor": "camera", "success": False, "outcome": "NO_PROGRESS",
                       "arrival_s": None, "known_arrival_s": 7.7, "ee_error_m": None, "replans": 40,
                       "contact_samples": 0, "committed_into_unknown": 0}]
            (bench / "data" / "online_scenes.json").write_text(json.dumps(scenes))
            out = render.render(bench, Path(tmp) / "docs", 1, str(HERE.parent.parent))
            md = (Path(tmp) / "docs" / "RESULTS.md").read_text()
            self.assertIn("## Online", md)
            self.assertIn("| s1 | camera | 9.1 | success | 52.4 | 1.2 | 80 | 0 | 0 |", md)
            self.assertIn("| recess | camera | 7.7 | **NO_PROGRESS** | - | - | 40 | 0 | 0 |", md)
            self.assertIn("| replan ms p95 | 40 | 60 | <= 50 | met | **not met** |", md)
            self.assertIn("| success (% of those) | 50 | 50 | >= 95 % | **not met** | **not met** |", md)
            self.assertIn("| camera | within_45deg | 2 | 2 | 1 | 50 | 1.2 |", md)
            self.assertIn("- camera: outcomes NO_PROGRESS 1\n  - random_1 (heading 170°): NO_PROGRESS: stalled", md)
            self.assertEqual(sorted(out["figures"]), ["online_map_growth.png", "online_replan_times.png"])
            self.assertEqual(sorted(referenced_figures(md)), sorted(out["figures"]))
            self.assertTrue(render.summary(bench / "online.json").startswith("camera 2 worlds, success 50 %"))

    def test_profile_section_and_progress_line(self):
        timing = {"scene": "s1", "status": "success", "runs": 3, "polyhedra": 3, "iterations": 55, "refinements": 1,
                  "windows": 0, "ms_total": 7.5, "ms_total_p95": 8.8, "ms_corridor": 0.6, "ms_nlp": 4.8,
                  "ms_audit": 1.0, "ms_rest": 1.1}
        buckets = {b: 0.0 for b, _ in perf_profile.BUCKETS}
        buckets.update({"slsqp (NLopt: the QP, line search, BFGS update)": 20.0, "end configuration": 9.5})
        prof = {"perf": "perf record -F 4999, self time per symbol",
                "scenes": [{"scene": "s1", "timing": timing, "perf_samples": 900, "buckets_pct": buckets,
                            "top_symbols": [{"pct": 8.1, "symbol": "am_planning::CoupledNlp::denseCheck",
                                             "dso": "libam_planning_planner.so"}]},
                           {"scene": "slalom14", "timing": dict(timing, scene="slalom14", ms_total=150.0)}]}
        with tempfile.TemporaryDirectory() as tmp:
            bench = Path(tmp) / "bench"
            bench.mkdir()
            (bench / "profile.json").write_text(json.dumps(prof))
            render.render(bench, Path(tmp) / "docs", 1, str(HERE.parent.parent))
            md = (Path(tmp) / "docs" / "RESULTS.md").read_text()
            self.assertIn("## Profile — where a plan's time goes", md)
            self.assertIn("| total (median) | 7.50 | 150.00 |", md)
            self.assertIn("| slsqp (NLopt: the QP, line search, BFGS update) | 20.0 | — |", md)
            self.assertNotIn("| octomap |", md)  # a stage no scene spends time in is left out
            self.assertIn("- 8.1 % `am_planning::CoupledNlp::denseCheck` (libam_planning_planner.so)", md)
            self.assertTrue(render.summary(bench / "profile.json").startswith("s1 7.5 ms (nlp 4.8); slalom14 150.0 ms"))
        # Symbols fall into the first matching stage.
        self.assertEqual(perf_profile.bucket_of("libnlopt.so.0", ".", "slsqp"), "slsqp (NLopt: the QP, line search, BFGS update)")
        self.assertEqual(perf_profile.bucket_of("libam_planning_planner.so", ".", "am_planning::CoupledNlp::denseCheck"),
                         "nlp: dense check (verification samples)")
        self.assertEqual(perf_profile.bucket_of("libc.so.6", ".", "_int_malloc"), "memory (malloc, free, copies)")
        self.assertEqual(perf_profile.bucket_of("x", ".", "unknown_function"), "other")

    def test_speed_targets_follow_the_numbers(self):
        ref = json.load(open(HERE / "speed_reference.json"))
        with tempfile.TemporaryDirectory() as tmp:
            data = Path(tmp)
            for s, ms in (("s1", 4.0), ("s2a", 6.0), ("s2b", 5.0)):
                T = ref["scenes"][s]["T_s"] * (1.004 if s == "s1" else 1.0)
                (data / f"speed_{s}.json").write_text(json.dumps({"polyhedron": entry(T, ms, iterations=18)}))
            (data / "speed_slalom.json").write_text(json.dumps(
                [{"gates": g, "polyhedra": p, "status": "success", "ms_median": m}
                 for g, p, m in ((3, 8, 20.0), (4, 11, 26.0), (12, 35, 90.0), (14, 41, 110.0))]))
            (data / "speed_replan.json").write_text(json.dumps({"calls": 36, "ms_p95": 8.0}))
            (data / "speed_geb079.txt").write_text(
                "geb079 grid 487 x 187 x 39 cells; routes: 60 pairs >= 15 m\n"
                "geb079 routes clearance 0.40 m, exact JPS: prepare 23.4 ms; 48 corridors: median 184.0 ms, p95 516.9 ms, "
                "path 1477.72 m in all; failures: 0 unreachable, 0 timeouts, 12 other (median 1 ms, max 4 ms)  [target]\n"
                "geb079 routes clearance 0.40 m, guided JPS (coarse factor 4): prepare 28.4 ms; 50 corridors: median 51.5 ms, "
                "p95 97.3 ms, path 1480.11 m in all; failures: 1 unreachable, 0 timeouts, 9 other (median 1 ms, max 2 ms)\n"
                "geb079 routes clearance 0.40 m, exact JPS + jump tables: prepare 160 ms; 60 corridors: median 90.0 ms, "
                "p95 99.0 ms, path 1477.72 m in all; failures: 0 unreachable, 0 timeouts, 0 other (median 0 ms, max 0 ms)\n"
                "geb079 routes clearance 0.60 m, exact JPS: prepare 1 ms; 41 corridors: median 2 ms, p95 3 ms, path 1 m in all; "
                "failures: 9 unreachable, 0 timeouts, 10 other (median 1 ms, max 2 ms)\n")
            fams = {f: {"polyhedron": {"success_pct": v["success_pct"], "instances": 8}} for f, v in ref["families_polyhedron"].items()}
            fams["building"]["polyhedron"]["success_pct"] = 50.0  # a regression
            (data / "families.json").write_text(json.dumps({"families": fams, "unsafe_successes": 0}))
            d = speed_report.build(data, data / "families.json", ref)
        t = {x["key"]: x for x in d["targets"]}
        self.assertTrue(t["s1_total_ms"]["pass"])
        self.assertFalse(t["s2a_total_ms"]["pass"])          # 6 ms > 5
        self.assertTrue(t["s1_iterations"]["pass"])          # 18 < the 61 before
        self.assertAlmostEqual(t["slalom_ratio"]["value"], (90.0 + 20.0 * 5 / 6) / 22.0)  # t(40) between 35 and 41, t(9) between 8 and 11
        self.assertFalse(t["slalom40_ms"]["pass"])
        self.assertTrue(t["replan_p95_ms"]["pass"])
        self.assertFalse(t["geb079_exact_p95_ms"]["pass"])
        self.assertTrue(t["geb079_guided_p95_ms"]["pass"])   # only the 0.40 m rows count
        self.assertTrue(t["geb079_exact_tables_p95_ms"]["pass"])  # its own row, not the exact one's
        self.assertEqual(d["geb079"]["exact"]["corridors"], 48)
        self.assertFalse(t["geb079_guided_tables_p95_ms"]["pass"])  # no row: not met
        self.assertAlmostEqual(t["T_change_pct"]["value"], 0.4, places=6)
        self.assertTrue(t["T_change_pct"]["pass"])
        self.assertFalse(t["families_success"]["pass"])      # building fell
        self.assertTrue(t["families_unsafe"]["pass"])
        with tempfile.TemporaryDirectory() as tmp:            # a missing figure is a target not met
            d = speed_report.build(tmp, None, ref)
        self.assertFalse(any(x["pass"] for x in d["targets"] if x["key"] != "families_unsafe"))
        self.assertIn("| S1 polyhedron total (median) |", speed_report.section(d))

    def test_verdicts_and_ratio_follow_the_numbers(self):
        with tempfile.TemporaryDirectory() as tmp:
            stages = write_small_bench(tmp, with_data=False)
        v = render.table3_verdicts(stages["table3"])
        self.assertTrue(v[1][1].startswith("yes"))    # C_x 0.2 -> 4.7
        self.assertTrue(v[2][1].startswith("no"))     # C_psi unchanged
        self.assertTrue(v[3][1].startswith("yes"))    # C_theta 0.006 -> 0.1: x16.7
        self.assertTrue(v[4][1].startswith("yes"))    # l4 = 0 refused
        q, t4, t16 = render.scaling_ratio(stages["scaling"])
        # medians 10 g^2 at 3 g polyhedra: t(4) between 10 (3) and 40 (6), t(16) between 40 (6) and 360 (18)
        self.assertAlmostEqual(t4, 10 + 30 * (4 - 3) / 3)
        self.assertAlmostEqual(t16, 40 + 320 * (16 - 6) / 12)
        self.assertAlmostEqual(q, t16 / t4)
        self.assertEqual(render.scaling_ratio(stages["scaling"], 9, 40)[0], None)  # 40 is beyond 18 polyhedra
        rows = [dict(r, polyhedra=p, ms_median=m) for r, p, m in zip(stages["scaling"], (8, 10, 41), (50.0, 60.0, 200.0))]
        q40, t9, t40 = render.scaling_ratio(rows, 9, 40)
        self.assertAlmostEqual(t9, 55.0)
        self.assertAlmostEqual(t40, 60.0 + 140.0 * 30 / 31)
        self.assertAlmostEqual(q40, t40 / t9)

    def test_no_data_no_figures(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_small_bench(Path(tmp) / "bench", with_data=False)
            out = render.render(Path(tmp) / "bench", Path(tmp) / "docs", 1, str(HERE.parent.parent))
            md = (Path(tmp) / "docs" / "RESULTS.md").read_text()
            self.assertNotIn("s1_scene.png", md)
            self.assertEqual(sorted(referenced_figures(md)), sorted(out["figures"]))


def bench_tool(*args):
    exe = Path(WS) / "devel" / "lib" / "am_planning" / "am_bench_planner"
    r = subprocess.run([str(exe), *args, "--runs", "1", "--max-time", "60"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise AssertionError(f"am_bench_planner {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


class ShapeTest(unittest.TestCase):
    def test_l4_sweep_trades_time_for_actuation(self):
        rows = bench_tool("--suite", "table4", "--l4", "1,0.1,0.01")
        self.assertEqual([r["status"] for r in rows], ["success"] * 3)
        T = [r["T"] for r in rows]
        act = [r["weights"][0] * r["C_x"] + r["weights"][1] * r["C_psi"] + r["weights"][2] * r["C_theta"] for r in rows]
        self.assertTrue(T[0] < T[1] < T[2], T)
        self.assertTrue(act[0] > act[1] > act[2], act)
        for r in rows:  # J is the documented combination
            w = r["weights"]
            self.assertAlmostEqual(r["J"], w[0] * r["C_x"] + w[1] * r["C_psi"] + w[2] * r["C_theta"] + w[3] * r["T"],
                                   places=6)

    def test_ablation_rows(self):
        rows = bench_tool("--suite", "table3")
        self.assertEqual([r["weights"] for r in rows],
                         [[10, 10, 10, 1], [0, 10, 10, 1], [10, 0, 10, 1], [10, 10, 0, 1], [10, 10, 10, 0]])
        self.assertEqual([r["status"] for r in rows[:4]], ["success"] * 4)
        self.assertEqual(rows[4]["status"], "invalid_request")
        self.assertIn("weights[3]", rows[4]["reason"])
        self.assertGreater(rows[1]["C_x"], rows[0]["C_x"])          # l1 = 0: jerk is free
        self.assertGreater(rows[3]["C_theta"], rows[0]["C_theta"])  # l3 = 0: joint rates are free

    def test_slalom_walls_grow_the_corridor(self):
        rows = bench_tool("--suite", "scaling", "--gates", "1,2")
        self.assertEqual([r["status"] for r in rows], ["success"] * 2)
        self.assertLess(rows[0]["polyhedra"], rows[1]["polyhedra"])
        self.assertLess(rows[0]["T"], rows[1]["T"])


def write_junit(path, result, suite_name, elapsed):
    cases = ET.Element("testsuite", name=suite_name, tests=str(result.testsRun),
                       failures=str(len(result.failures)), errors=str(len(result.errors)), time=f"{elapsed:.2f}")
    bad = {t.id(): ("failure", msg) for t, msg in result.failures}
    bad.update({t.id(): ("error", msg) for t, msg in result.errors})
    for test_id in result.ran:
        cls, name = test_id.rsplit(".", 1)
        cls = cls.replace("__main__", "test_bench")
        c = ET.SubElement(cases, "testcase", classname=cls, name=name)
        if test_id in bad:
            kind, msg = bad[test_id]
            ET.SubElement(c, kind, message=msg.strip().splitlines()[-1][:200]).text = msg
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(cases).write(path, encoding="utf-8", xml_declaration=True)


class Recorder(unittest.TextTestResult):
    def startTest(self, test):
        super().startTest(test)
        self.ran = getattr(self, "ran", []) + [test.id()]


def main():
    global WS
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ws", required=True, help="catkin workspace (for am_bench_planner)")
    ap.add_argument("--xml", required=True, help="JUnit result file")
    a = ap.parse_args()
    WS = a.ws
    t0 = time.monotonic()
    try:
        suite = unittest.defaultTestLoader.loadTestsFromModule(sys.modules[__name__])
        result = unittest.TextTestRunner(resultclass=Recorder, verbosity=1).run(suite)
        result.ran = getattr(result, "ran", [])
        write_junit(a.xml, result, "bench", time.monotonic() - t0)
        return 0 if result.wasSuccessful() else 1
    except Exception:  # noqa: BLE001 - a crash is a recorded failure, never a silent skip
        msg = traceback.format_exc()
        root = ET.Element("testsuite", name="bench", tests="1", failures="0", errors="1")
        c = ET.SubElement(root, "testcase", classname="bench", name="test_bench_runs")
        ET.SubElement(c, "error", message="test_bench.py crashed").text = msg
        Path(a.xml).parent.mkdir(parents=True, exist_ok=True)
        ET.ElementTree(root).write(a.xml, encoding="utf-8", xml_declaration=True)
        print(msg)
        return 1


if __name__ == "__main__":
    sys.exit(main())
