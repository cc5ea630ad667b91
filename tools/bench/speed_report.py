"""The `speed` stage (issue 20): its targets measured side by side, and its section of docs/RESULTS.md.

`python3 speed_report.py --data DIR [--families FILE] --reference FILE` reads the raw outputs
the stage wrote into DIR (speed_s1.json, speed_s2a.json, speed_s2b.json: am_bench_planner
--suite scenario; speed_slalom.json: --suite scaling; speed_replan.json: --suite replan;
speed_geb079.txt: am_bench_mapping --routes N) and prints speed.json:
  {reference_commit, targets: [{key, what, before, value, target, unit, pass}],
   control: {s1_sphere_ms_total: {before, now, before_evals, now_evals}} (the machine's speed),
   scenes: {s1|s2a|s2b: {T_s, T_change_pct, J, ms_total, ms_nlp, iterations}},
   geb079: {routes, exact|guided|exact_tables|guided_tables: {...}}, families: [{family, before_pct, now_pct, instances}]}
A target whose figure is missing is not met (pass false, value null).
"""
import argparse
import json
import re
import sys
from pathlib import Path


def _num(v, digits=2):
    return "—" if not isinstance(v, (int, float)) else f"{v:.{digits}f}"


ROUTE_LINE = re.compile(r"geb079 routes clearance 0\.40 m, (exact JPS|guided JPS)(?: \(coarse factor \d+\))?( \+ jump tables)?: "
                        r"[^;]*; (\d+) corridors: "
                        r"median ([\d.]+) ms, "
                        r"p95 ([\d.]+) ms.*failures: (\d+) unreachable, (\d+) timeouts, (\d+) other")
ROUTE_COUNT = re.compile(r"routes: (\d+) pairs")


def geb079_routes(text):
    """The 0.40 m clearance rows (the polyhedron planner's first search) of am_bench_mapping."""
    out = {}
    m = ROUTE_COUNT.search(text)
    out["routes"] = int(m.group(1)) if m else None
    for m in ROUTE_LINE.finditer(text):
        key = ("exact" if m.group(1).startswith("exact") else "guided") + ("_tables" if m.group(2) else "")
        out[key] = {"corridors": int(m.group(3)), "ms_median": float(m.group(4)), "ms_p95": float(m.group(5)),
                    "unreachable": int(m.group(6)), "timeouts": int(m.group(7)), "other_failures": int(m.group(8))}
    return out


def _load(path):
    try:
        return json.load(open(path))
    except (OSError, ValueError):
        return None


def build(data, families_path, ref):
    data = Path(data)
    scenes = {}
    for s in ("s1", "s2a", "s2b"):
        d = _load(data / f"speed_{s}.json") or {}
        p = d.get("polyhedron", {})
        T, T0 = p.get("T"), ref["scenes"][s]["T_s"]
        scenes[s] = {"status": p.get("status"), "T_s": T, "J": p.get("J"), "ms_total": p.get("ms_total"),
                     "ms_nlp": p.get("ms_nlp"), "iterations": p.get("iterations"), "runs": p.get("runs"),
                     "T_change_pct": 100.0 * (T - T0) / T0 if isinstance(T, (int, float)) else None}
    slalom = _load(data / "speed_slalom.json") or []
    import render  # the scaling stage's interpolation (imported here: render imports this module)
    ratio, t9, t40 = render.scaling_ratio(slalom, 9, 40) if slalom else (None, None, None)
    big = max((r for r in slalom if r.get("status") == "success"), key=lambda r: r["polyhedra"], default={})
    replan = _load(data / "speed_replan.json") or {}
    geb = geb079_routes(open(data / "speed_geb079.txt").read()) if (data / "speed_geb079.txt").exists() else {}
    fam_json = (_load(families_path) if families_path else None) or {}
    fam_now = fam_json.get("families", {})
    families = []
    for f, before in ref["families_polyhedron"].items():
        now = fam_now.get(f, {}).get("polyhedron", {})
        families.append({"family": f, "before_pct": before["success_pct"], "now_pct": now.get("success_pct"),
                         "instances": now.get("instances")})
    unsafe = fam_json.get("unsafe_successes")

    def target(key, what, value, limit, unit, before=None, lower_is_better=True):
        ok = isinstance(value, (int, float)) and (value <= limit if lower_is_better else value >= limit)
        return {"key": key, "what": what, "before": before, "value": value, "target": limit, "unit": unit, "pass": ok}

    rs = ref["scenes"]
    t_changes = [scenes[s]["T_change_pct"] for s in scenes]
    fam_ok = bool(families) and all(isinstance(f["now_pct"], (int, float)) and f["now_pct"] >= f["before_pct"]
                                    for f in families)
    routes = geb.get("routes") or 0
    targets = [
        target("s1_total_ms", "S1 polyhedron total (median)", scenes["s1"]["ms_total"], 5.0, "ms", rs["s1"]["ms_total"]),
        target("s2a_total_ms", "S2-A polyhedron total (median)", scenes["s2a"]["ms_total"], 5.0, "ms", rs["s2a"]["ms_total"]),
        target("s1_nlp_ms", "S1 polyhedron NLP (median)", scenes["s1"]["ms_nlp"], 2.5, "ms", rs["s1"]["ms_nlp"]),
        target("s1_iterations", "S1 SLSQP evaluations (fewer than before)", scenes["s1"]["iterations"],
               rs["s1"]["iterations"] - 1, "", rs["s1"]["iterations"]),
        target("slalom40_ms", f"slalom of {big.get('polyhedra', '—')} polyhedra (median)", big.get("ms_median"), 60.0,
               "ms", ref["slalom_ms_median_at_41"]),
        target("slalom_ratio", "t(40) / t(9) (median, interpolated in the polyhedron count)",
               ratio, 4.0, ""),
        target("replan_p95_ms", f"in-flight replans p95 ({replan.get('calls', '—')} calls)", replan.get("ms_p95"), 10.0,
               "ms", ref["replan_ms_p95"]),
        target("geb079_exact_p95_ms", f"geb079 corridors p95, exact JPS ({routes} routes)",
               geb.get("exact", {}).get("ms_p95") if routes >= 50 else None, 100.0, "ms", ref["geb079_p95_ms"]["exact"]),
        target("geb079_guided_p95_ms", f"geb079 corridors p95, guided JPS ({routes} routes)",
               geb.get("guided", {}).get("ms_p95") if routes >= 50 else None, 100.0, "ms", ref["geb079_p95_ms"]["guided"]),
        target("geb079_exact_tables_p95_ms", f"geb079 corridors p95, exact JPS + jump tables ({routes} routes)",
               geb.get("exact_tables", {}).get("ms_p95") if routes >= 50 else None, 100.0, "ms", ref["geb079_p95_ms"]["exact"]),
        target("geb079_guided_tables_p95_ms", f"geb079 corridors p95, guided JPS + jump tables ({routes} routes)",
               geb.get("guided_tables", {}).get("ms_p95") if routes >= 50 else None, 100.0, "ms",
               ref["geb079_p95_ms"]["guided"]),
        target("T_change_pct", "largest T change on S1 / S2-A / S2-B (%)",
               max((abs(t) for t in t_changes), default=None) if all(isinstance(t, (int, float)) for t in t_changes) else None,
               0.5, "%"),
        {"key": "families_success", "what": "family success rates (polyhedron) equal or higher", "before": None,
         "value": sum(1 for f in families if f["now_pct"] is not None and f["now_pct"] >= f["before_pct"]),
         "target": len(families), "unit": "families", "pass": fam_ok},
        target("families_unsafe", "unsafe successes in the families", unsafe, 0, "", ref["families_unsafe"]),
    ]
    sphere = ((_load(data / "speed_s1.json") or {}).get("sphere") or {})
    control = {"s1_sphere_ms_total": {"before": ref["s1_sphere"]["ms_total"], "now": sphere.get("ms_total"),
                                      "before_evals": ref["s1_sphere"]["iterations"], "now_evals": sphere.get("iterations")}}
    return {"reference_commit": ref["commit"], "targets": targets, "control": control, "scenes": scenes, "slalom": slalom,
            "t40_ms": t40, "t9_ms": t9, "replan": replan, "geb079": geb, "families": families}


def summary(d):
    """The stage's one progress line."""
    met = [t for t in d.get("targets", []) if t.get("pass")]
    s = d.get("scenes", {})
    return (f"{len(met)}/{len(d.get('targets', []))} targets met; S1 {_num(s.get('s1', {}).get('ms_total'))} ms "
            f"(nlp {_num(s.get('s1', {}).get('ms_nlp'))}, {s.get('s1', {}).get('iterations')} evals), "
            f"S2-A {_num(s.get('s2a', {}).get('ms_total'))} ms")


def section(d):
    out = ["## Speed — issue 20's targets side by side", "",
           "Stage `speed` (tools/bench.d/90-speed.sh), in one run on this machine: `am_bench_planner --suite scenario` on "
           "S1, S2-A and S2-B and `--suite scaling --gates 3,4,12,14` (medians of >= 21 runs), `--suite replan` (36 "
           "in-flight replans), `am_bench_mapping --routes 60` (geb079.bt routes >= 15 m apart, 0.40 m search "
           "clearance), and this run's `families` stage. \"Before\" is the commit the issue starts from "
           f"(`{d.get('reference_commit')}`, tools/bench/speed_reference.json). The T change is against that commit; a "
           "target without its figure is not met.", "",
           "| target | before | now | target | met |", "|---|---|---|---|---|"]
    for t in d.get("targets", []):
        unit = f" {t['unit']}" if t.get("unit") else ""
        op = ">=" if t["key"] == "families_success" else "<="
        out.append(f"| {t['what']} | {_num(t.get('before'))} | {_num(t.get('value'))}{unit} | {op} {_num(t['target'])} | "
                   f"{'yes' if t.get('pass') else '**no**'} |")
    c = d.get("control", {}).get("s1_sphere_ms_total")
    if c:
        out += ["", f"The machine's speed, for comparing the columns: the sphere envelope on S1 (whose rows issue 20 leaves "
                f"alone) took {_num(c.get('before'))} ms ({c.get('before_evals')} SLSQP evaluations) at the reference "
                f"commit and {_num(c.get('now'))} ms ({c.get('now_evals')} evaluations) in this run."]
    out += ["", "| scene | T (s) | T change (%) | J | total (ms) | NLP (ms) | SLSQP evaluations |", "|---|---|---|---|---|---|---|"]
    for name, s in d.get("scenes", {}).items():
        out.append(f"| {name} | {_num(s.get('T_s'), 4)} | {_num(s.get('T_change_pct'))} | {_num(s.get('J'), 4)} | "
                   f"{_num(s.get('ms_total'))} | {_num(s.get('ms_nlp'))} | {s.get('iterations')} |")
    geb = d.get("geb079", {})
    for k in ("exact", "guided", "exact_tables", "guided_tables"):
        g = geb.get(k)
        if g:
            label = k.replace("_tables", " JPS + jump tables") if k.endswith("_tables") else f"{k} JPS"
            out += ["", f"geb079 {label}: {g['corridors']} corridors of {geb.get('routes')} routes, median "
                    f"{_num(g['ms_median'], 1)} ms, p95 {_num(g['ms_p95'], 1)} ms; failures: {g['unreachable']} "
                    f"unreachable, {g['timeouts']} timeouts, {g['other_failures']} other."]
    fams = d.get("families", [])
    if fams:
        out += ["", "Family success (polyhedron, %), before -> now: " +
                ", ".join(f"{f['family']} {_num(f['before_pct'], 1)} -> {_num(f['now_pct'], 1)}" for f in fams) + "."]
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--data", required=True)
    ap.add_argument("--families")
    ap.add_argument("--reference", required=True)
    a = ap.parse_args(argv)
    json.dump(build(a.data, a.families, json.load(open(a.reference))), sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
