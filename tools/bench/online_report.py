"""The `online` section of docs/RESULTS.md (issue 18 §7; stage tools/bench.d/48-online.sh): the
table of both sensors with the targets next to the figures, the camera by start heading, the
families, what failed, and two figures from the stage data in <bench-out>/data/:
  online_snapshot.json  am_bench_online --snapshot-json (three map snapshots of one flight)
  online_flights.json   am_bench_online --flights-json (every flight, with its replan times)
Used by render.py (section, figures, summary); matplotlib comes from bench_figures._plt().
"""
import json
import math
from pathlib import Path

SENSORS = ("camera", "lidar")
# (key, label, target text, test(value, sensor, summary) -> bool or None)
ROWS = [
    ("worlds", "worlds flown", "", None),
    ("known_solved", "worlds the known-map planner solves", "", None),
    ("success_rate", "success (% of those)", ">= 95 %", lambda v, s, r: v >= 95.0),
    ("contacts", "flights whose flown hull touched a box", "0", lambda v, s, r: v == 0),
    ("committed_into_unknown", "committed trajectories into unknown/occupied", "0", lambda v, s, r: v == 0),
    ("t_ratio_median", "arrival time online / known map (median)", "<= 1.5 (lidar; camera within 45°)",
     lambda v, s, r: v <= 1.5 if s == "lidar" else None),
    ("replans_per_flight", "replans per flight (mean)", "", None),
    ("replan_ms_p50", "replan ms p50", "", None),
    ("replan_ms_p95", "replan ms p95", "<= 50", lambda v, s, r: v <= 50.0),
    ("replan_in_flight_ms_p95", "replan ms p95 in flight (from a moving reference; from rest the cap is 1 s)", "", None),
    ("insert_ms_p95", "cloud insertion ms p95", "<= 20 camera / <= 40 lidar",
     lambda v, s, r: v <= (20.0 if s == "camera" else 40.0)),
    ("sensor_ms_p95", "sensor frame ms p95", "<= 10", lambda v, s, r: v <= 10.0),
    ("replans_late", "replans late (result after t0, refused)", "", None),
    ("replans_without_commit", "replans with nothing to commit", "", None),
    ("min_separation_m", "smallest flown hull-box separation (m)", "", None),
]


def _num(v):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"
    return str(v)


def _verdict(ok):
    return "" if ok is None else ("met" if ok else "**not met**")


def summary(d):
    """The stage's one progress line."""
    parts = []
    for s in SENSORS:
        r = d.get(s)
        if isinstance(r, dict):
            parts.append(f"{s} {r.get('worlds')} worlds, success {_num(r.get('success_rate'))} %, contacts "
                         f"{r.get('contacts')}, into unknown {r.get('committed_into_unknown')}, replan p95 "
                         f"{_num(r.get('replan_ms_p95'))} ms, t_ratio {_num(r.get('t_ratio_median'))}")
    return "; ".join(parts) or "no sensor results"


def _main_table(d):
    sensors = [s for s in SENSORS if isinstance(d.get(s), dict)]
    head = "| figure | " + " | ".join(sensors) + " | target | " + " | ".join(f"{s}: met?" for s in sensors) + " |"
    out = [head, "|" + "---|" * (2 + 2 * len(sensors))]
    for key, label, target, test in ROWS:
        vals = [d[s].get(key) for s in sensors]
        verdicts = []
        for s, v in zip(sensors, vals):
            ok = test(v, s, d[s]) if test and isinstance(v, (int, float)) else None
            if key == "t_ratio_median" and s == "camera":
                within = (d[s].get("by_heading") or {}).get("within_45deg") or {}
                w = within.get("t_ratio_median")
                ok = (w <= 1.5) if isinstance(w, (int, float)) else None
            verdicts.append(_verdict(ok))
        out.append(f"| {label} | " + " | ".join(_num(v) for v in vals) + f" | {target} | " + " | ".join(verdicts) + " |")
    return "\n".join(out)


def _groups_table(d, key, title):
    rows = ["| sensor | " + title + " | worlds | known-map solved | succeeded | success % | t_ratio median |",
            "|---|---|---|---|---|---|---|"]
    for s in SENSORS:
        for g, v in sorted(((d.get(s) or {}).get(key) or {}).items()):
            rows.append(f"| {s} | {g} | {v.get('worlds')} | {v.get('known_solved')} | {v.get('succeeded')} | "
                        f"{_num(v.get('success_rate'))} | {_num(v.get('t_ratio_median'))} |")
    return "\n".join(rows)


def _failures(d, data):
    p = Path(data) / "online_flights.json"
    flights = json.load(open(p)) if p.exists() else []
    lines = []
    for s in SENSORS:
        r = d.get(s) or {}
        bad = {k: v for k, v in (r.get("outcomes") or {}).items() if k != "success"}
        lines.append(f"- {s}: outcomes " + (", ".join(f"{k} {v}" for k, v in sorted(bad.items())) or "all success"))
        failed = [f for f in flights if f.get("sensor") == s and f.get("known_success") and not f.get("success")]
        for f in failed[:8]:
            lines.append(f"  - {f['world']} (heading {_num(f.get('heading_deg'))}°): {f['outcome']}: "
                         f"{(f.get('reason') or '')[:160]}")
        if len(failed) > 8:
            lines.append(f"  - ... {len(failed) - 8} more in the stage data (online_flights.json)")
    return "\n".join(lines)


def _scenes(data):
    p = Path(data) / "online_scenes.json"
    if not p.exists():
        return []
    rows = ["| scene | sensor | known map: arrival s | online | arrival s | EE error cm | replans | contacts | "
            "committed into unknown |", "|---|---|---|---|---|---|---|---|---|"]
    for f in json.load(open(p)):
        ok = f.get("success")
        rows.append(f"| {f['world']} | {f['sensor']} | {_num(f.get('known_arrival_s'))} | "
                    f"{f['outcome'] if ok else '**' + f['outcome'] + '**'} | {_num(f.get('arrival_s')) if ok else '-'} | "
                    f"{_num(100.0 * f['ee_error_m']) if ok and f.get('ee_error_m') is not None else '-'} | "
                    f"{f.get('replans')} | {f.get('contact_samples')} | {f.get('committed_into_unknown')} |")
    return ["The issue's scenes (config/scenarios: S1, S2-A, a window, a recess, a wall behind a corner), one "
            "flight each per sensor, the same way (`am_bench_online --worlds 0 --families 0 --scenario FILE ...`):",
            "", "\n".join(rows), ""]


def section(d, figs, data):
    text = ["## Online — flights from an empty map with the simulated camera and lidar", "",
            f"Stage `online` (tools/bench.d/48-online.sh, am_bench_online): {d.get('random_worlds')} seeded random "
            f"worlds (am_bench_random_worlds' kind, seeds from {d.get('seed')}) plus {d.get('families_each')} each of "
            f"the window, recess and slalom families, {d.get('worlds')} worlds; each flown from an empty map (free "
            f"bubble {_num(d.get('bubble_radius_m'))} m at the start) with the camera and with the lidar, closed loop "
            "through RecedingHorizon, the bridge's sampler and the simulator in simulated time (solve times charged), "
            f"and once on the known map (baseline: {(d.get('known_map') or {}).get('solved')} of "
            f"{(d.get('known_map') or {}).get('worlds')} solved and flown). {d.get('threads')} threads, "
            f"{_num(d.get('wall_s'))} s wall.", "",
            _main_table(d), "",
            "By start heading (random worlds start at any yaw; the yaw rate limit is 0.1 rad/s):", "",
            _groups_table(d, "by_heading", "start heading vs goal direction"), "",
            "By family:", "", _groups_table(d, "by_family", "family"), ""] + _scenes(data) + [
            "What failed (of the worlds the known-map planner solves):", "", _failures(d, data)]
    for f in figs:
        text += ["", f"![{f['caption']}](figures/{f['file']})", "", f"*{f['caption']}*"]
    return "\n".join(text)


def _box_xy(b):
    cx, cy = (b["min"][0] + b["max"][0]) / 2, (b["min"][1] + b["max"][1]) / 2
    hx, hy = (b["max"][0] - b["min"][0]) / 2, (b["max"][1] - b["min"][1]) / 2
    c, s = math.cos(b.get("yaw") or 0.0), math.sin(b.get("yaw") or 0.0)
    pts = [(cx + c * x - s * y, cy + s * x + c * y) for x, y in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy))]
    return [p[0] for p in pts], [p[1] for p in pts]


def fig_map_growth(plt, snap, out):
    shots = snap.get("snapshots") or []
    if not shots:
        return None
    fig, axes = plt.subplots(1, len(shots), figsize=(4.6 * len(shots), 4.8), squeeze=False)
    lo, hi = snap["bounds_min"], snap["bounds_max"]
    for ax, s in zip(axes[0], shots):
        if s["known_free"]:
            f = list(zip(*s["known_free"]))
            ax.scatter(f[0], f[1], s=9, marker="s", color="#cfe8cf", linewidths=0, label="known free (CoM layer)")
        if s["occupied"]:
            o = list(zip(*s["occupied"]))
            ax.scatter(o[0], o[1], s=6, marker="s", color="k", linewidths=0, label="occupied voxels")
        for i, b in enumerate(snap["boxes"]):
            x, y = _box_xy(b)
            ax.plot(x, y, color="tab:gray", lw=0.8, ls=":", label="true boxes" if i == 0 else None)
        for key, col, lab in (("committed", "tab:blue", "committed"), ("optimistic", "tab:orange", "optimistic")):
            if s[key]:
                p = list(zip(*s[key]))
                ax.plot(p[0], p[1], color=col, lw=2 if key == "committed" else 1.5,
                        ls="-" if key == "committed" else "--", label=lab)
        ax.plot(s["position"][0], s["position"][1], "o", color="tab:blue", ms=6, label="robot")
        ax.plot(snap["goal"][0], snap["goal"][1], "r*", ms=11, label="EE goal")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_title(f"t = {s['t']:.1f} s")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    axes[0][0].legend(loc="best", fontsize=7)
    fig.suptitle(f"The map growing along one flight ({snap['world']}, {snap['sensor']}; top view)")
    return out


def fig_replan_times(plt, flights, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    drawn = False
    for s, col in (("camera", "tab:blue"), ("lidar", "tab:orange")):
        ms = sorted(m for f in flights if f["sensor"] == s for m in f.get("replan_ms", []))
        if not ms:
            continue
        drawn = True
        lo, top = max(min(ms), 0.1), max(max(ms), 1.0)
        bins = [lo * (top / lo) ** (i / 60) for i in range(61)] if top > lo else 10
        axes[0].hist(ms, bins=bins, color=col, alpha=0.5, label=f"{s} ({len(ms)} replans)")
        axes[1].plot(ms, [(i + 1) / len(ms) for i in range(len(ms))], color=col, label=s)
    if not drawn:
        return None
    for ax in axes:
        ax.set_xscale("log")
        ax.axvline(50, color="k", ls="--", lw=0.8, label="target p95 50 ms")
        ax.grid(alpha=0.3)
        ax.set_xlabel("replan time (ms, log scale; wall clock: plan + commitment)")
        ax.legend()
    axes[0].set_ylabel("replans")
    axes[1].set_ylabel("fraction of replans")
    axes[1].axhline(0.95, color="gray", ls=":", lw=0.8)
    axes[0].set_title("histogram")
    axes[1].set_title("cumulative distribution")
    return out


def figures(results, data, figdir, plt_factory, save):
    """The online figures; [{file, caption}] for those whose data exists."""
    if not isinstance(results.get("online"), dict):
        return []
    data, figdir = Path(data), Path(figdir)
    figs = []
    snap_p, flights_p = data / "online_snapshot.json", data / "online_flights.json"
    if snap_p.exists():
        snap = json.load(open(snap_p))
        plt = plt_factory()
        out = fig_map_growth(plt, snap, figdir / "online_map_growth.png")
        if out:
            figs.append({"file": save(plt, plt.gcf(), out),
                         "caption": f"Online flight {snap['world']} with the {snap['sensor']}: the map at the first, "
                                    "a middle and the last commit (occupied voxels black, known-free cells of the CoM's "
                                    "layer green, committed trajectory blue, optimistic rest orange dashed)"})
        else:
            plt.close("all")
    if flights_p.exists():
        plt = plt_factory()
        out = fig_replan_times(plt, json.load(open(flights_p)), figdir / "online_replan_times.png")
        if out:
            figs.append({"file": save(plt, plt.gcf(), out),
                         "caption": "Replan times of the online flights (histogram and CDF), target p95 <= 50 ms"})
        else:
            plt.close("all")
    return figs
