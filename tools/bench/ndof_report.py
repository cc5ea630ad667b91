#!/usr/bin/python3
"""Stage `ndof` (issue 22): the planner with arms of 2, 3 and 5 joints on S1, S2-A, the recess
scene and the window and recess families.

    ndof_report.py --run --am-plan AM_PLAN --families AM_BENCH_FAMILIES --repo REPO --runs N > ndof.json
    (render.py calls summary() and section() on that JSON)

Each arm plans each scene `runs` times (am_plan, one plan per call; a call's JSON gives its
status, T and the planner's own timers). The 2-DoF arm is the shipped robot (robot.yaml, its
closed-form end configuration); the others come from config/arms/*.urdf with the scenes of
config/scenarios/arms/ (the same maps and goals, a start with one joint angle per joint). The
families (am_bench_families --family window|recess [--arm NAME], 12 instances each, the
polyhedron envelope) are made per arm: their feasible-by-construction motions carry that arm's
hull (config/arms/NAME.yaml families.carry_joints / straight_arm).
Targets (issue 22): success within 5 points of the 2-DoF arm; median time <= 2x the 2-DoF
arm's for 3 joints and <= 3x for 5."""
import argparse
import json
import statistics
import subprocess
import sys

ARMS = [("shipped", 2, None), ("planar3", 3, "planar3"), ("wrist3", 3, "wrist3"), ("arm5", 5, "arm5")]
SCENES = ["s1", "s2a", "recess"]
TIME_FACTOR = {3: 2.0, 5: 3.0}


def _p95(v):
    s = sorted(v)
    return s[min(len(s) - 1, int(round(0.95 * (len(s) - 1))))] if s else None


def family_rows(bench_families, arm, dof, urdf, tmp):
    rows = []
    for family in ("window", "recess"):
        out = f"{tmp}/ndof_{arm}_{family}.json"
        cmd = [bench_families, "--family", family, "--json", out] + ([] if urdf is None else ["--arm", urdf])
        p = subprocess.run(cmd, capture_output=True, text=True)
        try:
            d = json.load(open(out))
            r = d["families"][family]["polyhedron"]
        except (OSError, ValueError, KeyError):
            rows.append({"arm": arm, "dof": dof, "scene": f"{family} family", "runs": 0, "success_pct": 0.0,
                         "ms_median": None, "ms_p95": None, "T_median": None, "unsafe": None,
                         "failures": [f"am_bench_families exit {p.returncode}: {p.stderr.strip()[-200:]}"]})
            continue
        rows.append({"arm": arm, "dof": dof, "scene": f"{family} family", "runs": r["instances"],
                     "success_pct": float(r["success_pct"]), "ms_median": r["median_total_ms"],
                     "ms_p95": r["p95_total_ms"], "T_median": r["median_T_s"], "unsafe": r["unsafe"],
                     "failures": sorted(r["failures"].keys())})
    return rows


def run(am_plan, bench_families, repo, runs, tmp):
    rows = []
    for arm, dof, urdf in ARMS:
        for scene in SCENES:
            path = f"{repo}/config/scenarios/{scene}.yaml" if urdf is None else f"{repo}/config/scenarios/arms/{scene}_{urdf}.yaml"
            cmd = [am_plan, "--scenario", path, "--max-time", "30"] + ([] if urdf is None else ["--urdf", f"{repo}/config/arms/{urdf}.urdf"])
            ms, T, ok, reasons = [], [], 0, set()
            for _ in range(runs):
                p = subprocess.run(cmd, capture_output=True, text=True)
                try:
                    d = json.loads(p.stdout)
                except ValueError:
                    reasons.add(f"exit {p.returncode}")
                    continue
                if d.get("status") == "success":
                    ok += 1
                    ms.append(d["time_ms"]["total"])
                    T.append(d["arrival_time_s"])
                else:
                    reasons.add(str(d.get("reason"))[:120])
            rows.append({"arm": arm, "dof": dof, "scene": scene, "runs": runs, "success_pct": 100.0 * ok / runs,
                         "ms_median": statistics.median(ms) if ms else None, "ms_p95": _p95(ms),
                         "T_median": statistics.median(T) if T else None, "failures": sorted(reasons)})
        rows += family_rows(bench_families, arm, dof, urdf, tmp)
    # Per arm over the scenes, against the 2-DoF arm.
    base = {r["scene"]: r for r in rows if r["dof"] == 2}
    arms = []
    for arm, dof, _ in ARMS:
        mine = [r for r in rows if r["arm"] == arm]
        success = statistics.mean(r["success_pct"] for r in mine)
        ratios = [r["ms_median"] / base[r["scene"]]["ms_median"] for r in mine
                  if r["ms_median"] and base[r["scene"]]["ms_median"]]
        ratio = statistics.median(ratios) if ratios else None
        entry = {"arm": arm, "dof": dof, "success_pct": success, "time_ratio_median": ratio}
        if dof != 2:
            base_success = statistics.mean(r["success_pct"] for r in base.values())
            entry["success_target_met"] = success >= base_success - 5.0
            entry["time_target"] = TIME_FACTOR.get(dof)
            entry["time_target_met"] = ratio is not None and dof in TIME_FACTOR and ratio <= TIME_FACTOR[dof]
        arms.append(entry)
    return {"scenes": SCENES + ["window family", "recess family"], "rows": rows, "arms": arms,
            "unsafe_successes": sum(r.get("unsafe") or 0 for r in rows)}


def _n(v, d=2):
    return "—" if not isinstance(v, (int, float)) else f"{v:.{d}f}"


def summary(d):
    return "; ".join(f"{a['arm']} ({a['dof']} DoF) {_n(a['success_pct'], 0)} %, time x{_n(a['time_ratio_median'])}"
                     for a in d.get("arms", []))


def section(d):
    out = ["## Arms of N joints (issue 22)", "",
           "Stage `ndof` (tools/bench.d/25-ndof.sh, tools/bench/ndof_report.py): `am_plan` on S1, S2-A and the recess "
           "scene with the shipped 2-DoF arm (robot.yaml) and the arms of config/arms/ (`--urdf`; scenes in "
           "config/scenarios/arms/: the same maps and goals, a start with one angle per joint), "
           f"{d['rows'][0]['runs'] if d.get('rows') else '?'} plans each, and the window and recess families made for "
           "each arm's hull (`am_bench_families --family window|recess --arm NAME`, 12 instances each, polyhedron "
           "envelope; the runs column counts instances); times are the planner's own (median, p95).", "",
           "| arm | DoF | scene | success | median ms | p95 ms | median T (s) |", "|---|---|---|---|---|---|---|"]
    for r in d.get("rows", []):
        out.append(f"| {r['arm']} | {r['dof']} | {r['scene']} | {_n(r['success_pct'], 0)} % | {_n(r['ms_median'])} | "
                   f"{_n(r['ms_p95'])} | {_n(r['T_median'])} |")
    out += ["", "Per arm, against the 2-DoF arm (targets: success within 5 points; median time <= 2x for 3 joints, "
            "<= 3x for 5; the time ratio is the median over the scenes of median / the 2-DoF median):", "",
            "| arm | DoF | success | time ratio | target met |", "|---|---|---|---|---|"]
    for a in d.get("arms", []):
        met = "—" if a["dof"] == 2 else ("yes" if a.get("success_target_met") and a.get("time_target_met") else "no")
        out.append(f"| {a['arm']} | {a['dof']} | {_n(a['success_pct'], 0)} % | {_n(a['time_ratio_median'])} | {met} |")
    out += ["", f"Unsafe successes in the families (the exact audit against the boxes): {d.get('unsafe_successes')}."]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--am-plan", required=True)
    ap.add_argument("--families", required=True, help="am_bench_families")
    ap.add_argument("--tmp", default="/tmp")
    ap.add_argument("--repo", required=True)
    ap.add_argument("--runs", type=int, default=21)
    a = ap.parse_args()
    json.dump(run(a.am_plan, a.families, a.repo, a.runs, a.tmp), sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
