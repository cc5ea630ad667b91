#!/usr/bin/python3
"""Renders the evidence of `make bench`: merges every <bench-out>/*.json (one per stage, the
file name is the key) into <docs>/results.json, writes <docs>/RESULTS.md and the PNG figures
in <docs>/figures/. Never edit the outputs by hand: re-run `make bench`.

    render.py --bench-out .ws/bench --docs docs [--runs 21]
    render.py --summary .ws/bench/table1.json      # the one progress line of a stage

Known keys get their own section (table1, table2, s2b, table3, table4, scaling, closed_loop,
replan, soak, online); any other key (random_worlds, families, ...) is rendered generically as a
table, followed by the stage's own figures <bench-out>/figures/<key>*.png (copied into
docs/figures/); a key that is absent is skipped. Figures come from the stage data in <bench-out>/data/
(am_plan --csv / --geometry output, closed-loop recordings); a figure without its data is
skipped and not referenced. Figures measured elsewhere (the paper, the reference code) come
from tools/bench/reference.json, with their source.
"""
import argparse
import datetime
import json
import math
import os
import platform
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bench_figures  # noqa: E402  (matplotlib is imported there, lazily per figure)
import online_report  # noqa: E402
import profile_report  # noqa: E402
import speed_report  # noqa: E402
import ndof_report  # noqa: E402

KNOWN = ["table1", "table2", "s2b", "table3", "table4", "scaling", "closed_loop", "replan", "soak", "online", "profile", "speed", "ndof"]
UNITS = ("C_x = integral |x'''|^2 dt in m^2/s^5, C_psi = integral psi'^2 dt in rad^2/s, "
         "C_theta = integral |theta'|^2 dt in rad^2/s (unweighted, SI units)")


# ------------------------------------------------------------------ formatting helpers

def num(v, digits=3):
    """A number for a table: '—' for missing/None/NaN, else `digits` significant digits."""
    if v is None or isinstance(v, bool):
        return "—" if v is None else ("yes" if v else "no")
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            return "—"
        if v == 0:
            return "0"
        a = abs(v)
        if a >= 1e5 or a < 1e-3:
            return f"{v:.{max(1, digits - 1)}e}"
        if isinstance(v, int):
            return str(v)
        decimals = max(0, digits - 1 - int(math.floor(math.log10(a))))
        return f"{v:.{decimals}f}"
    return str(v)


def ratio(a, b):
    if not isinstance(a, (int, float)) or not isinstance(b, (int, float)) or b == 0:
        return None
    if not (math.isfinite(a) and math.isfinite(b)):
        return None
    return a / b


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        out.append("| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in r) + " |")
    return "\n".join(out)


def cell(v):
    if isinstance(v, dict) and all(not isinstance(x, (dict, list)) for x in v.values()):
        return ", ".join(f"{k} {num(x)}" for k, x in v.items()) or "—"
    if isinstance(v, list) and all(not isinstance(x, (dict, list)) for x in v):
        return ", ".join(num(x) for x in v) or "—"
    if isinstance(v, (dict, list)):
        s = json.dumps(v, separators=(",", ":"))
        return s if len(s) <= 100 else s[:97] + "..."
    return num(v)


def generic(value):
    """Any JSON value as markdown: list of objects / object of objects -> a table, object of
    scalars -> a key/value table, anything else -> a code block."""
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        keys = []
        for v in value:
            keys += [k for k in v if k not in keys]
        return table(keys, [[cell(v.get(k)) for k in keys] for v in value])
    if isinstance(value, dict) and value and all(isinstance(v, dict) for v in value.values()):
        leaves = list(flatten(value, []))  # nested objects: one row per innermost object
        keys = []
        for _, v in leaves:
            keys += [k for k in v if k not in keys]
        return table(["name"] + keys, [[" / ".join(p)] + [cell(v.get(k)) for k in keys] for p, v in leaves])
    if isinstance(value, dict) and value:
        parts, nested = [], []
        for k, v in value.items():
            if isinstance(v, (dict, list)) and v and generic_is_table(v):
                nested.append(f"**{k}**\n\n" + generic(v))
            else:
                parts.append([k, cell(v)])
        text = table(["key", "value"], parts) if parts else ""
        return "\n\n".join([text] + nested).strip()
    return "```\n" + json.dumps(value, indent=1)[:4000] + "\n```"


def flatten(value, path):
    """(path, object) for the innermost objects of nested objects (an object whose values are
    all objects is descended into)."""
    if isinstance(value, dict) and value and all(isinstance(v, dict) for v in value.values()):
        for k, v in value.items():
            yield from flatten(v, path + [str(k)])
    else:
        yield path, value


def generic_is_table(v):
    return (isinstance(v, list) and all(isinstance(x, dict) for x in v)) or \
        (isinstance(v, dict) and all(isinstance(x, dict) for x in v.values()))


def summary(path):
    """One line about a stage's JSON: statuses of its cases."""
    try:
        d = json.load(open(path))
    except (OSError, ValueError) as e:
        return f"no result ({e})"

    def status_of(x):
        return x.get("status") if isinstance(x, dict) else None

    if Path(path).stem == "online" and isinstance(d, dict):
        return online_report.summary(d)
    if Path(path).stem == "profile" and isinstance(d, dict):
        return profile_report.summary(d)
    if Path(path).stem == "speed" and isinstance(d, dict):
        return speed_report.summary(d)
    if Path(path).stem == "ndof" and isinstance(d, dict):
        return ndof_report.summary(d)

    if isinstance(d, list):
        st = [status_of(x) for x in d]
        if all(s is None for s in st):
            return f"{len(d)} rows"
        ok = sum(1 for s in st if s == "success")
        return f"{len(d)} cases, {ok} success" + ("" if ok == len(d) else f", others: {', '.join(sorted(set(str(s) for s in st if s != 'success')))}")
    if isinstance(d, dict) and isinstance(d.get("status"), str) and "failures" in d:  # the soak
        e = d.get("ee_error_m", {})
        return (f"{d['status']}: {d.get('succeeded')}/{d.get('goals')} goals succeeded, max EE error "
                f"{num(e.get('max'))} m, {(d.get('contact') or {}).get('contact_samples')} contact samples, RSS growth "
                f"{num((d.get('rss_kb') or {}).get('growth'))}" + ("" if not d.get("failures") else f"; {'; '.join(d['failures'])}"))
    if isinstance(d, dict):
        parts = []
        for k, v in d.items():
            s = status_of(v)
            if s is not None:
                extra = ""
                if isinstance(v, dict) and isinstance(v.get("ms_total"), (int, float)):
                    extra = f" {v['ms_total']:.1f} ms"
                    if isinstance(v.get("T"), (int, float)):
                        extra += f", T {v['T']:.2f} s"
                parts.append(f"{k} {s}{extra}")
            elif isinstance(v, (int, float)) and k in ("ms_median", "ms_p95", "accepted_fraction", "ee_error_m"):
                parts.append(f"{k} {num(v)}")
        return "; ".join(parts) if parts else f"{len(d)} keys"
    return "written"


# ------------------------------------------------------------------ header

def git(*args, cwd=None):
    try:
        return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def header_fields(repo, runs):
    commit = git("rev-parse", "--short=12", "HEAD", cwd=repo) or "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)docs", cwd=repo)
    cpu = platform.processor() or "unknown"
    try:
        names = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")]
        if names:
            cpu = f"{names[0]} ({len(names)} logical CPUs)"
    except OSError:
        pass
    return {"commit": commit + ("-dirty" if dirty else ""),
            "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
            "cpu": cpu, "runs": runs}


# ------------------------------------------------------------------ sections

def ms_seconds(ms):
    return None if ms is None else ms


def section_scenario(key, title, res, ref, figs, extra=None):
    """A paper table: this project's rows (plus `extra` = (label, results) rows, e.g. S2-B in
    Table II), the rows measured elsewhere, end-effector accuracy, ratios, figures."""
    lines = [f"## {title}", ""]
    cols = ["source", "envelope", "status", "T (s)", "path (m)", "corridor (ms)", "NLP (ms)", "total (ms)",
            "C_x", "C_psi", "C_theta", "J"]
    rows = []
    own = [("this project", res)] + ([extra] if extra else [])
    for label, r in own:
        for env in ("polyhedron", "sphere"):
            e = r.get(env)
            if not isinstance(e, dict):
                continue
            rows.append([label, env, e.get("status"), num(e.get("T")), num(e.get("path_m")), num(e.get("ms_corridor")),
                         num(e.get("ms_nlp")), num(e.get("ms_total")), num(e.get("C_x")), num(e.get("C_psi")),
                         num(e.get("C_theta")), num(e.get("J"))])
    sources = [("paper", "paper (measured elsewhere)"), ("reference_code", "reference code (measured elsewhere)"),
               ("reference_code_side_by_side", "reference code, side-by-side run (measured elsewhere)")]
    for sk, label in sources:
        block = (ref.get(sk) or {}).get(key) or {}
        for env in ("polyhedron", "sphere"):
            e = block.get(env)
            if not e:
                continue
            rows.append([label, env, e.get("status", "success"), num(e.get("T")), num(e.get("path_m")), "—", "—",
                         num(e.get("ms_total")), "—", "—", "—", num(e.get("J"))])
    lines.append(table(cols, rows))
    w = next((res[e].get("weights") for e in ("polyhedron", "sphere") if isinstance(res.get(e), dict)), None)
    lines += ["", f"J = l1 C_x + l2 C_psi + l3 C_theta + l4 T (paper eq. 20a) with (l1, l2, l3, l4) = "
              f"{tuple(w) if w else '—'}; {UNITS}. Compute times of this project are medians of "
              f"{next((res[e].get('runs') for e in ('polyhedron', 'sphere') if isinstance(res.get(e), dict)), '?')} runs."]
    # end-effector accuracy
    acc = []
    for label, r in own:
        for env in ("polyhedron", "sphere"):
            e = r.get(env)
            if isinstance(e, dict) and e.get("status") == "success":
                acc.append([label, env, num(e.get("ee_error_m")), num(e.get("direction_error_deg")),
                            num(e.get("direction_range_excess")), num(e.get("min_clearance_m")), e.get("segments"),
                            e.get("iterations")])
            elif isinstance(e, dict):
                acc.append([label, env, "—", "—", "—", "—", e.get("segments"), f"{e.get('status')}: {e.get('reason')}"])
    if acc:
        lines += ["", table(["plan", "envelope", "final EE position error (m)", "direction error (deg)",
                             "direction range excess", "min hull clearance (m)", "segments", "SLSQP evaluations"], acc)]
    # ratios
    rrows = []
    for env in ("polyhedron", "sphere"):
        e = res.get(env)
        if not isinstance(e, dict) or e.get("status") != "success":
            continue
        p = ((ref.get("paper") or {}).get(key) or {}).get(env) or {}
        rc = ((ref.get("reference_code") or {}).get(key) or {}).get(env) or {}
        rs = ((ref.get("reference_code_side_by_side") or {}).get(key) or {}).get(env) or {}
        rrows.append([env, num(ratio(e.get("T"), p.get("T"))), num(ratio(e.get("path_m"), p.get("path_m"))),
                      num(ratio(p.get("ms_total"), e.get("ms_total"))), num(ratio(e.get("T"), rc.get("T"))),
                      num(ratio(rc.get("ms_total"), e.get("ms_total"))), num(ratio(rs.get("J"), e.get("J")))])
    if rrows and key in ("table1", "table2"):
        lines += ["", "Ratios (this project against the figures measured elsewhere; compute ratios compare different "
                  "machines for the paper):", "",
                  table(["envelope", "T / paper T", "path / paper path", "paper compute / ours",
                         "T / reference-code T", "reference-code compute / ours", "reference-code J / our J"], rrows)]
    notes = []
    for sk, label in sources:
        block = (ref.get(sk) or {}).get(key) or {}
        for env, e in block.items():
            if isinstance(e, dict) and e.get("note"):
                notes.append(f"{label}, {env}: {e['note']}.")
    if notes:
        lines += [""] + ["- " + n for n in notes]
    for f in figs:
        lines += ["", f"![{f['caption']}](figures/{f['file']})", "", f"*{f['caption']}*"]
    return "\n".join(lines)


TABLE3_FINDINGS = [
    (None, "reference row"),
    ("C_x", "dropping l1 raises C_x"),
    ("C_psi", "dropping l2 raises C_psi"),
    ("C_theta", "dropping l3 makes C_theta explode"),
    ("fail", "without the time penalty the optimisation fails"),
]


def table3_verdicts(rows):
    """Row by row: does the paper's qualitative finding hold here? Computed from the numbers."""
    base = rows[0] if rows and rows[0].get("status") == "success" else None
    out = []
    for i, r in enumerate(rows):
        kind, finding = TABLE3_FINDINGS[i] if i < len(TABLE3_FINDINGS) else (None, "")
        if kind is None:
            verdict = "—"
        elif kind == "fail":
            if r.get("status") == "success":
                verdict = f"no: it plans (T = {num(r.get('T'))} s)"
            else:
                verdict = f"yes: refused up front ({r.get('status')})"
        elif base is None or r.get("status") != "success":
            verdict = f"cannot tell ({r.get('status')})"
        else:
            q = ratio(r.get(kind), base.get(kind))
            if q is None:
                verdict = "cannot tell"
            elif kind == "C_theta":
                verdict = (f"yes: x{num(q)}" if q >= 10 else (f"partly: rises x{num(q)}, no explosion (< x10)"
                                                              if q > 1.05 else f"no: x{num(q)}"))
            elif q > 1.05:
                verdict = f"yes: x{num(q)}"
            else:
                verdict = f"no: x{num(q)} ({'unchanged within 5 %' if q >= 0.95 else 'it falls'})"
                w = base.get("weights") or [1, 1, 1, 1]
                share = ratio(w[["C_x", "C_psi", "C_theta"].index(kind)] * base[kind], base.get("J"))
                if share is not None and share < 1e-3:
                    verdict += f"; the term is {num(share)} of J in the reference row, so there is nothing to trade"
        out.append((finding, verdict))
    return out


def section_table3(rows, ref):
    paper = (ref.get("paper") or {}).get("table3") or []
    lines = ["## Table III — weight ablation on S2-A", "",
             f"Units: {UNITS}. The paper's columns: {(ref.get('paper') or {}).get('table3_units', '')}. "
             "'holds here?' compares each row with the reference row, computed from the numbers above "
             "(a rise: more than 5 %; an explosion: more than x10).", ""]
    verdicts = table3_verdicts(rows)
    trs = []
    for i, r in enumerate(rows):
        p = paper[i] if i < len(paper) else {}
        paper_txt = p.get("status") or f"{num(p.get('C_x'))} / {num(p.get('C_psi'))} / {num(p.get('C_theta'))} / {num(p.get('T'))}"
        trs.append([str(tuple(r.get("weights", []))), r.get("status"), num(r.get("C_x")), num(r.get("C_psi")),
                    num(r.get("C_theta")), num(r.get("T")), num(r.get("J")), paper_txt, verdicts[i][0], verdicts[i][1]])
    lines.append(table(["(l1, l2, l3, l4)", "status", "C_x", "C_psi", "C_theta", "T (s)", "J",
                        "paper C_x / C_psi / C_theta / T (measured elsewhere)", "paper's finding", "holds here?"], trs))
    fail = rows[4] if len(rows) > 4 else None
    if fail is not None:
        lines += ["", "**l4 = 0.** " + (
            f"The planner does not run the optimisation: it refuses the request with status `{fail.get('status')}` "
            f"and the reason \"{str(fail.get('reason')).strip().rstrip(';')}\". Without the time term, every cost integral of eq. (20a) "
            "shrinks as the trajectory is slowed down (the jerk integral falls like T^-5, the rate integrals like T^-1), "
            "so the cost has no minimiser: its infimum 0 is approached only as T -> infinity. The paper's solver "
            "runs and fails; this planner names the cause before solving."
            if fail.get("status") != "success" else
            f"The planner returned a plan (T = {num(fail.get('T'))} s) although the cost has no minimiser without "
            "the time term: the solver stopped at its iteration or time cap.")]
    return "\n".join(lines)


def monotone(values, rising):
    v = [x for x in values if isinstance(x, (int, float))]
    if len(v) < 2 or len(v) != len(values):
        return None
    return all((b > a) if rising else (b < a) for a, b in zip(v, v[1:]))


def section_table4(rows, ref, figs):
    paper = {p["l4"]: p["T"] for p in (ref.get("paper") or {}).get("table4") or []}
    lines = ["## Table IV — time-weight sweep on S2-A (l1 = l2 = l3 = 10)", "", f"Units: {UNITS}.", ""]
    trs, actuation = [], []
    for r in rows:
        w = r.get("weights") or [10, 10, 10, r.get("l4")]
        a = None
        if r.get("status") == "success":
            a = w[0] * r["C_x"] + w[1] * r["C_psi"] + w[2] * r["C_theta"]
        actuation.append(a)
        pt = paper.get(r.get("l4"))
        trs.append([num(r.get("l4")), r.get("status"), num(r.get("T")), num(pt), num(ratio(r.get("T"), pt)),
                    num(r.get("C_x")), num(r.get("C_psi")), num(r.get("C_theta")), num(a), num(r.get("J"))])
    lines.append(table(["l4", "status", "T (s)", "paper T (s, measured elsewhere)", "T / paper T", "C_x", "C_psi",
                        "C_theta", "l1 C_x + l2 C_psi + l3 C_theta", "J"], trs))
    t_up = monotone([r.get("T") for r in rows], True)
    a_down = monotone(actuation, False)
    per = {k: monotone([r.get(k) for r in rows], False) for k in ("C_x", "C_psi", "C_theta")}
    yn = {True: "yes", False: "no", None: "cannot tell (a row failed)"}
    lines += ["", f"- T rises monotonically as l4 falls: **{yn[t_up]}**.",
              f"- The weighted actuation cost l1 C_x + l2 C_psi + l3 C_theta falls monotonically: **{yn[a_down]}**.",
              "- Each term falls monotonically: " + ", ".join(f"{k} {yn[v]}" for k, v in per.items()) + "."]
    for f in figs:
        lines += ["", f"![{f['caption']}](figures/{f['file']})", "", f"*{f['caption']}*"]
    return "\n".join(lines)


def scaling_ratio(rows, a=4, b=16):
    """t(b)/t(a) of the median total time, linearly interpolated in the polyhedron count over
    the successful instances (duplicate counts averaged); None when outside the measured range."""
    pts = {}
    for r in rows:
        if r.get("status") == "success" and isinstance(r.get("ms_median"), (int, float)):
            pts.setdefault(r["polyhedra"], []).append(r["ms_median"])
    xs = sorted(pts)
    ys = [sum(pts[x]) / len(pts[x]) for x in xs]

    def at(x):
        for (x0, y0), (x1, y1) in zip(zip(xs, ys), zip(xs[1:], ys[1:])):
            if x0 <= x <= x1:
                return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
        return ys[xs.index(x)] if x in xs else None
    ta, tb = at(a), at(b)
    return (tb / ta if ta and tb else None), ta, tb


def growth_exponent(rows):
    """Slope of log(median time) against log(polyhedra) over the successful instances."""
    pts = [(math.log(r["polyhedra"]), math.log(r["ms_median"])) for r in rows
           if r.get("status") == "success" and r.get("polyhedra", 0) > 0 and (r.get("ms_median") or 0) > 0]
    if len({x for x, _ in pts}) < 2:
        return None
    mx, my = sum(x for x, _ in pts) / len(pts), sum(y for _, y in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def section_scaling(rows, figs):
    lines = ["## Scaling — planning time against the corridor size", "",
             "Generated slaloms (am_bench_planner --suite scaling): walls across a 4 m wide hall, each leaving a 1.5 m gap "
             "on alternating sides, position-only end-effector goal past the last wall; S1's robot, limits and weights. "
             "The corridor decomposition decides the polyhedron count.", ""]
    lines.append(table(["walls", "polyhedra", "segments", "status", "median total (ms)", "p95 total (ms)",
                        "median NLP (ms)", "median corridor (ms)", "T (s)", "runs"],
                       [[r.get("gates"), r.get("polyhedra"), r.get("segments"), r.get("status"), num(r.get("ms_median")),
                         num(r.get("ms_p95")), num(r.get("ms_nlp_median")), num(r.get("ms_corridor_median")),
                         num(r.get("T")), r.get("runs")] for r in rows]))
    q40, t9, t40 = scaling_ratio(rows, 9, 40)
    verdict = "not measured" if q40 is None else ("meets" if q40 <= 5.0 else "misses")
    ok_ms = [r["ms_median"] for r in rows if r.get("status") == "success" and isinstance(r.get("ms_median"), (int, float))]
    lines += ["", f"**t(40) / t(9) = {num(q40)}** (median total time at about 40 and 9 polyhedra, {num(t40)} ms / "
              f"{num(t9)} ms; issue 12 asks <= 5: {verdict}). The slowest successful median: "
              f"{num(max(ok_ms) if ok_ms else None)} ms."]
    q, ta, tb = scaling_ratio(rows)
    lines += ["", f"t(16) / t(4) = {num(q)} (median total time at 16 and 4 polyhedra, {num(tb)} ms / {num(ta)} ms, "
              "linearly interpolated between measured polyhedron counts)."]
    k = growth_exponent(rows)
    if k is not None:
        lines[-1] += (f" A least-squares fit of log(time) against log(polyhedra) over the successful instances gives "
                      f"time ~ polyhedra^{num(k)}.")
    failed = [r for r in rows if r.get("status") != "success"]
    if failed:
        lines[-1] += (" No plan at " + ", ".join(f"{r.get('polyhedra')} polyhedra ({r.get('status')}: {r.get('reason')})"
                                                  for r in failed) + ".")
    for f in figs:
        lines += ["", f"![{f['caption']}](figures/{f['file']})", "", f"*{f['caption']}*"]
    return "\n".join(lines)


def section_closed_loop(res, figs):
    lines = ["## Closed loop — the real nodelets and the simulator, headless", "",
             "headless.launch (simulator + mapping + planning + bridge in one nodelet manager), the scenario's goal sent "
             "through the planning service, one flight each; the end-effector is measured from odometry + joint states through the arm's "
             "forward kinematics. Tracking error: flown minus planned end-effector position at the same time since the "
             "trajectory's start stamp (it includes the along-track lag of the simulated controllers); distance to the "
             "planned path: to the nearest planned point, whatever its time.", ""]
    rows = []
    for k, e in res.items():
        if not isinstance(e, dict):
            continue
        rows.append([k, e.get("status"), num(e.get("plan_ms")), num(e.get("T")), num(e.get("ee_error_m")),
                     num(e.get("direction_error_deg")), num(e.get("tracking_error_max_m")),
                     num(e.get("tracking_error_rms_m")), num(e.get("path_deviation_max_m")), num(e.get("setpoint_rate_hz")),
                     num(e.get("setpoint_longest_gap_ms")), num(e.get("min_box_clearance_m"))])
    lines.append(table(["scenario", "status", "plan (ms)", "T (s)", "final EE position error (m)",
                        "final direction error (deg)", "max tracking error (m)", "RMS tracking error (m)",
                        "max distance to the planned path (m)",
                        "setpoint rate (Hz)", "longest setpoint gap (ms)", "min hull-box clearance (m)"], rows))
    for k, e in res.items():
        if isinstance(e, dict) and e.get("reason"):
            lines += ["", f"- {k}: {e['reason']}"]
    for f in figs:
        lines += ["", f"![{f['caption']}](figures/{f['file']})", "", f"*{f['caption']}*"]
    return "\n".join(lines)


def section_replan(r):
    lines = ["## Replanning latency", "",
             f"{r.get('calls')} in-flight replans (each once) through the planner core (am_bench_planner --suite replan): from the "
             f"reference state (position, velocity, acceleration, yaw and joint rates) at "
             f"{', '.join(f'{100 * f:.0f} %' for f in r.get('states_fraction_of_T', []))} of the S2-A plan, to the goal "
             f"and the goal moved by {', '.join(str(m) for m in r.get('goal_moves_m', []))} m. Accepted: a success "
             f"within replan_lead_time = {num(r.get('replan_lead_time_s'))} s (config/planning.yaml), the time the "
             "planning nodelet gives a replan before the new trajectory starts.", "",
             table(["median (ms)", "p95 (ms)", "max (ms)", "success fraction", "accepted fraction"],
                   [[num(r.get("ms_median")), num(r.get("ms_p95")), num(r.get("ms_max")), num(r.get("success_fraction")),
                     num(r.get("accepted_fraction"))]])]
    if r.get("failures"):
        lines += ["", "Failed replans:", "", generic(r["failures"])]
    return "\n".join(lines)


def section_soak(r):
    t, c, e, rss = r.get("time", {}), r.get("contact", {}), r.get("ee_error_m", {}), r.get("rss_kb", {})
    lines = ["## Soak — consecutive goals through the whole stack", "",
             f"`{r.get('command', 'tools/bench/soak.py')}`: {r.get('goals')} consecutive goals to the headless "
             f"{r.get('scenario', 's2a')} stack (simulator, mapping, planning and bridge nodelets in one manager), each sent "
             "once the previous one has been flown and has settled: seeded end-effector hops of 0.5-1.5 m clear of the boxes, "
             "the direction modes none / fixed / range in turn, every 10th goal deliberately infeasible (end-effector inside a "
             "box, outside the map, approach direction straight up). Simulated time runs faster than real time: the simulator "
             f"drives /clock (time_scale {num(r.get('time_scale'))}), every rate of the stack stays as configured in "
             f"simulated time; {num(t.get('simulated_s'))} s simulated in {num(t.get('wall_s'))} s wall "
             f"({num(t.get('speedup'))} x). Contact: the robot hull (the planner's model) at every odometry sample with the "
             "joint state then, against the scenario's boxes (am_flown_contact, exact separating-axis test).", "",
             f"**{r.get('status')}**" + ("" if not r.get("failures") else ": " + "; ".join(r["failures"])), ""]
    fz = r.get("feasible", {})
    res = r.get("results", {})
    rows = [["goals (feasible + infeasible)", f"{r.get('goals')} ({fz.get('sent')} + {r.get('goals', 0) - (fz.get('sent') or 0)})"],
            ["exactly one PlanResult per goal", num(res.get("exactly_one_per_goal"))
             + f" (missing {res.get('missing')}, duplicated {res.get('duplicated')})"],
            ["feasible goals succeeded", f"{fz.get('succeeded')} / {fz.get('sent')}"],
            ["successes flown (bridge plan active to the end)", f"{r.get('flown')} / {r.get('succeeded')}"],
            ["final EE error on successes: median / p95 / max (m)",
             f"{num(e.get('median'))} / {num(e.get('p95'))} / {num(e.get('max'))} (over {num(e.get('tolerance'))}: "
             f"{e.get('over_tolerance')})"],
            ["odometry samples checked, in contact", f"{c.get('samples')}, {c.get('contact_samples')}"],
            ["smallest hull-box separation (m)", num(c.get("min_separation_m"))],
            [f"manager VmRSS at goal {rss.get('from_goal')} / at the last (kB)",
             f"{rss.get('at_from')} / {rss.get('at_last')} (growth {num(100 * rss['growth']) if isinstance(rss.get('growth'), (int, float)) else '—'} %)"],
            ["manager VmRSS: largest from that goal on (kB), least-squares slope (kB per goal)",
             f"{rss.get('max_from')}, {num(rss.get('slope_kb_per_goal'))}"],
            ["plan time of successes: median / p95 (ms)",
             f"{num(r.get('plan_ms', {}).get('median'))} / {num(r.get('plan_ms', {}).get('p95'))}"],
            ["arrival time T of successes: median / max (s)",
             f"{num(r.get('T_s', {}).get('median'))} / {num(r.get('T_s', {}).get('max'))}"]]
    lines.append(table(["check", "value"], rows))
    lines += ["", table(["direction mode (feasible)", "sent", "succeeded"],
                        [[m, v.get("sent"), v.get("succeeded")] for m, v in r.get("by_mode", {}).items()])]
    lines += ["", table(["infeasible kind", "sent", "refused", "PlanResult statuses"],
                        [[k, v.get("sent"), v.get("refused"), ", ".join(str(x) for x in v.get("statuses", []))]
                         for k, v in r.get("infeasible", {}).items()])]
    if fz.get("failure_reasons"):
        lines += ["", "Feasible goals that failed, by reason:", "",
                  table(["reason", "goals"], [[k, v] for k, v in fz["failure_reasons"].items()])]
    return "\n".join(lines)


SCHEMA = """## Schema of results.json

Top level: `commit` (string, short hash, `-dirty` when the tracked sources differed from it),
`date` (UTC), `cpu`, `runs` (runs per timed case), `figures` (list of file names under
docs/figures/), `reference` (the figures measured elsewhere, with their `source`), and one key
per bench stage (`tools/bench.d/NN-<name>.sh` writes `<name>`). Units: s, m, ms, rad, deg as
named; `null` = not available (e.g. a failed plan).

- `table1`, `table2`, `s2b`: `{polyhedron: ENTRY, sphere: ENTRY}` for S1, S2-A, S2-B.
  ENTRY = `{status, reason, weights: [l1, l2, l3, l4], runs, ms_corridor, ms_nlp, ms_total,
  ms_total_p95, T, path_m, C_x, C_psi, C_theta, J, segments, polyhedra, iterations,
  min_clearance_m, ee_error_m, direction_error_deg, direction_range_excess}`; times are medians
  (ms) over `runs`; C_x in m^2/s^5, C_psi and C_theta in rad^2/s (unweighted integrals);
  J = l1 C_x + l2 C_psi + l3 C_theta + l4 T.
- `table3`: list of ENTRY, weights (10,10,10,1), (0,10,10,1), (10,0,10,1), (10,10,0,1), (10,10,10,0).
- `table4`: list of ENTRY + `l4`, for l4 = 1, 1e-1, 1e-2, 1e-3, 1e-4.
- `profile`: `{scenes: [{scene, timing: {scene, status, runs, polyhedra, iterations, refinements,
  windows, ms_total, ms_total_p95, ms_corridor, ms_nlp, ms_audit, ms_rest}, perf_samples,
  buckets_pct: {stage: % of the perf samples}, top_symbols: [{pct, symbol, dso}]}], perf}`
  (`perf`: how it was recorded, or why it was unavailable; then the timings only).
- `speed`: `{reference_commit, targets: [{key, what, before, value, target, unit, pass}], control:
  {s1_sphere_ms_total: {before, now, before_evals, now_evals}} (the machine's speed), scenes:
  {s1|s2a|s2b: {status, T_s, T_change_pct, J, ms_total, ms_nlp, iterations, runs}}, slalom: [as
  scaling], t40_ms, t9_ms, replan: (as replan), geb079: {routes, exact|guided: {corridors,
  ms_median, ms_p95, unreachable, timeouts, other_failures}}, families: [{family, before_pct,
  now_pct, instances}]}` (issue 20; "before" from tools/bench/speed_reference.json).
- `scaling`: list of `{gates, polyhedra, segments, status, reason, ms_median, ms_p95,
  ms_nlp_median, ms_corridor_median, T, runs}` (ms of the total planning time).
- `closed_loop`: `{s1: CL, s2a: CL}`, CL = `{status, reason, plan_ms, T, ee_error_m,
  direction_error_deg, tracking_error_max_m, tracking_error_rms_m, path_deviation_max_m,
  setpoint_topic, setpoint_rate_hz, setpoint_longest_gap_ms (both over [0, T] of the flight),
  min_box_clearance_m, odometry_samples}` (m, deg, Hz, ms).
- `replan`: `{calls, ms_median, ms_p95, ms_max, replan_lead_time_s, success_fraction,
  accepted_fraction, states_fraction_of_T, goal_moves_m, failures}`.
- `soak`: `{status (pass/fail), failures, goals, seed, scenario, time_scale, command, succeeded,
  feasible {sent, succeeded, failure_reasons}, by_mode {none|fixed|range: {sent, succeeded}},
  infeasible {inside_obstacle|outside_map|unreachable_direction: {sent, refused, statuses}},
  statuses {PlanResult status: goals}, results {exactly_one_per_goal, missing, duplicated,
  unexpected_ids}, flown, ee_error_m {median, p95, max, over_tolerance, tolerance},
  direction_error_deg {median, max}, plan_ms {median, p95}, T_s {median, max}, contact {samples,
  contact_samples, nonfinite, min_separation_m, where, goals_touching}, rss_kb {from_goal, at_from,
  at_last, growth (fraction), limit, series}, time {wall_s, simulated_s, speedup}}`; the goals one by
  one in `$BENCH_OUT/data/soak_goals.json`.
- `ndof`: `{scenes, rows: [{arm, dof, scene, runs, success_pct, ms_median, ms_p95, T_median,
  failures}], arms: [{arm, dof, success_pct, time_ratio_median, success_target_met, time_target,
  time_target_met}], families}` (issue 22; tools/bench/ndof_report.py).
- `online`: `{worlds, random_worlds, families_each, seed, threads, max_sim_s, bubble_radius_m, wall_s,
  camera: S, lidar: S, known_map {worlds, solved}, targets}`, S = `{worlds, success_rate (% of the
  worlds the known-map planner solves), contacts (flights), committed_into_unknown, t_ratio_median,
  replans_per_flight, replan_ms_p50, replan_ms_p95, replan_in_flight_ms_p95, replans_in_flight,
  insert_ms_p95, sensor_ms_p95, known_solved,
  succeeded, contact_samples, known_map_contacts, min_separation_m, committed, replans, replans_late,
  replans_refused, replans_without_commit, replan_ms_max, insert_ms_p50, insert_ms_max, sensor_ms_p50,
  sensor_ms_max, t_ratio_p95, outcomes, by_heading {within_45deg|beyond_45deg: G}, by_family {random|
  window|recess|slalom: G}}`, G = `{worlds, known_solved, succeeded, success_rate, t_ratio_median}`;
  the flights one by one in `$BENCH_OUT/data/online_flights.json`.
- any other key (e.g. `random_worlds`, `families`): written by its own stage, rendered
  generically as a table (with the stage's own `$BENCH_OUT/figures/<key>*.png`, if any); its
  stage script documents its fields.
"""


# ------------------------------------------------------------------ main

def render(bench_out, docs, runs, repo):
    bench_out, docs = Path(bench_out), Path(docs)
    results = {}
    for f in sorted(bench_out.glob("*.json")):
        try:
            results[f.stem] = json.load(open(f))
        except ValueError as e:
            results[f.stem] = {"status": "unreadable", "reason": str(e)}
    ref = json.load(open(HERE / "reference.json"))
    head = header_fields(repo, runs)
    figdir = docs / "figures"
    figdir.mkdir(parents=True, exist_ok=True)
    for old in figdir.glob("*.png"):
        old.unlink()
    data = bench_out / "data"
    figs = bench_figures.make_all(results, ref, data, figdir)  # {section: [{file, caption}]}
    online_figs = online_report.figures(results, data, figdir, bench_figures._plt, bench_figures.save)
    if online_figs:
        figs["online"] = online_figs

    md = ["# Results", "",
          f"Generated by `make bench` (tools/bench.sh -> tools/bench/render.py) from docs/results.json; do not edit. "
          f"Commit `{head['commit']}`, {head['date']}, CPU: {head['cpu']}. "
          f"Timings are medians of {runs} runs on this machine (fewer where a section says so); "
          "figures labelled \"measured elsewhere\" are copied from tools/bench/reference.json with their source.", ""]
    sections = []
    if "table1" in results:
        sections.append(section_scenario("table1", "Table I — Scenario 1 (one wall, position goal)", results["table1"],
                                         ref, figs.get("table1", [])))
    if "table2" in results:
        s2b = ("this project, S2-B (direction range, eq. 21)", results["s2b"]) if "s2b" in results else None
        sections.append(section_scenario("table2", "Table II — Scenario 2-A (four boxes, fixed approach direction) "
                                         "and S2-B (direction range)", results["table2"], ref, figs.get("table2", []),
                                         extra=s2b))
    elif "s2b" in results:
        sections.append(section_scenario("s2b", "Scenario 2-B — direction range (paper eq. 21)", results["s2b"], ref,
                                         figs.get("s2b", [])))
    if "table3" in results and isinstance(results["table3"], list):
        sections.append(section_table3(results["table3"], ref))
    if "table4" in results and isinstance(results["table4"], list):
        sections.append(section_table4(results["table4"], ref, figs.get("table4", [])))
    if "profile" in results and isinstance(results["profile"], dict):
        sections.append(profile_report.section(results["profile"]))
    if "speed" in results and isinstance(results["speed"], dict):
        sections.append(speed_report.section(results["speed"]))
    if "scaling" in results and isinstance(results["scaling"], list):
        sections.append(section_scaling(results["scaling"], figs.get("scaling", [])))
    if "closed_loop" in results and isinstance(results["closed_loop"], dict):
        sections.append(section_closed_loop(results["closed_loop"], figs.get("closed_loop", [])))
    if "replan" in results and isinstance(results["replan"], dict):
        sections.append(section_replan(results["replan"]))
    if "soak" in results and isinstance(results["soak"], dict):
        sections.append(section_soak(results["soak"]))
    if "online" in results and isinstance(results["online"], dict):
        sections.append(online_report.section(results["online"], figs.get("online", []), data))
    if "ndof" in results and isinstance(results["ndof"], dict):
        sections.append(ndof_report.section(results["ndof"]))
    for k, v in results.items():
        if k in KNOWN:
            continue
        text = f"## {k}\n\n(stage `{k}`, rendered generically)\n\n" + generic(v)
        for png in sorted((bench_out / "figures").glob(f"{k}*.png")):  # a stage's own figures
            shutil.copyfile(png, figdir / png.name)
            figs.setdefault(k, []).append({"file": png.name, "caption": f"stage {k}: {png.stem}"})
            text += f"\n\n![stage {k}: {png.stem}](figures/{png.name})"
        sections.append(text)
    md += ["## Contents", ""] + [f"- {s.splitlines()[0][3:]}" for s in sections] + [""]
    md += [s + "\n" for s in sections]
    md.append(SCHEMA)
    out = dict(head)
    out["figures"] = sorted(f["file"] for fl in figs.values() for f in fl)
    out["reference"] = ref
    out.update(results)
    docs.mkdir(parents=True, exist_ok=True)
    with open(docs / "results.json", "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    with open(docs / "RESULTS.md", "w") as f:
        f.write("\n".join(md))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench-out", help="folder of the stage JSON files ($BENCH_OUT)")
    ap.add_argument("--docs", help="output folder (docs/)")
    ap.add_argument("--runs", type=int, default=21, help="runs per timed case (for the header)")
    ap.add_argument("--repo", default=str(HERE.parent.parent), help="git checkout for the commit field")
    ap.add_argument("--summary", help="print the one progress line of a stage JSON file and exit")
    a = ap.parse_args(argv)
    if a.summary:
        print(summary(a.summary))
        return 0
    if not a.bench_out or not a.docs:
        ap.error("--bench-out and --docs are required")
    out = render(a.bench_out, a.docs, a.runs, a.repo)
    print(f"render: {os.path.join(a.docs, 'RESULTS.md')}, results.json ({len(out) - 6} stage keys), "
          f"{len(out['figures'])} figures")
    return 0


if __name__ == "__main__":
    sys.exit(main())
