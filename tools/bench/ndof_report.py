#!/usr/bin/python3
"""Stage `ndof` (issue 22): the planner with arms of 2, 3 and 5 joints on S1, S2-A and the recess.

    ndof_report.py --run --am-plan AM_PLAN --repo REPO --runs N > ndof.json   (the stage)
    (render.py calls summary() and section() on that JSON)

Each arm plans each scene `runs` times (am_plan, one plan per call; a call's JSON gives its
status, T and the planner's own timers). The 2-DoF arm is the shipped robot (robot.yaml, its
closed-form end configuration); the others come from config/arms/*.urdf with the scenes of
config/scenarios/arms/ (the same maps and goals, a start with one joint angle per joint).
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


def run(am_plan, repo, runs):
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
    return {"scenes": SCENES, "rows": rows, "arms": arms,
            "families": "not run: the window/recess families generate 2-joint motions (scene_families.cpp)"}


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
           f"{d['rows'][0]['runs'] if d.get('rows') else '?'} plans each; times are the planner's own (median, p95).", "",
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
    out += ["", f"Families: {d.get('families')}."]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", action="store_true")
    ap.add_argument("--am-plan", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--runs", type=int, default=21)
    a = ap.parse_args()
    json.dump(run(a.am_plan, a.repo, a.runs), sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
