"""The `profile` stage's section of docs/RESULTS.md (issue 20): where a plan's time goes."""


def _num(v, digits=2):
    return "—" if not isinstance(v, (int, float)) else f"{v:.{digits}f}"


def summary(d):
    """The stage's one progress line."""
    parts = []
    for s in d.get("scenes", []):
        t = s.get("timing", {})
        parts.append(f"{s.get('scene')} {_num(t.get('ms_total'), 1)} ms (nlp {_num(t.get('ms_nlp'), 1)})")
    return "; ".join(parts) + f"; perf: {d.get('perf')}"


def section(d):
    scenes = d.get("scenes", [])
    names = [s.get("scene") for s in scenes]
    out = ["## Profile — where a plan's time goes", "",
           "Stage `profile` (tools/bench.d/15-profile.sh): the polyhedron planner on S1, S2-A and a slalom of 14 walls "
           "(`am_bench_planner --suite profile`, medians of its runs), recorded with `perf record` "
           f"({d.get('perf')}); each sampled symbol is assigned to a pipeline stage by tools/bench/perf_profile.py "
           "(inlined code counts in the function it was inlined into). The perf shares are of the whole process, "
           "which also builds the map once and starts up; the timers are of the plans alone.", "",
           "Median wall-clock time per stage (ms; the planner's own timers, in a run without the profiler):", "",
           "| | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    rows = [("polyhedra", "polyhedra", 0), ("SLSQP evaluations", "iterations", 0),
            ("dense-check refinements", "refinements", 0), ("windows", "windows", 0),
            ("total (median)", "ms_total", 2), ("total (p95)", "ms_total_p95", 2), ("corridor", "ms_corridor", 2),
            ("NLP (all rounds and windows)", "ms_nlp", 2), ("audit", "ms_audit", 2),
            ("rest: end configuration, time allocation, verification", "ms_rest", 2)]
    for label, key, digits in rows:
        out.append(f"| {label} | " + " | ".join(_num(s.get("timing", {}).get(key), digits) for s in scenes) + " |")
    if any("buckets_pct" in s for s in scenes):
        buckets = list(next(s for s in scenes if "buckets_pct" in s)["buckets_pct"].keys())
        out += ["", "Share of the perf samples per stage (%; samples: " +
                ", ".join(f"{s.get('scene')} {s.get('perf_samples', '—')}" for s in scenes) + "):", "",
                "| stage | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
        for b in buckets:
            vals = [s.get("buckets_pct", {}).get(b) for s in scenes]
            if all(not v for v in vals):
                continue
            out.append(f"| {b} | " + " | ".join(_num(v, 1) for v in vals) + " |")
        for s in scenes:
            top = s.get("top_symbols", [])
            if top:
                out += ["", f"Top symbols, {s.get('scene')} (% self):", ""]
                out += [f"- {t['pct']:.1f} % `{t['symbol']}` ({t['dso']})" for t in top]
    return "\n".join(out)
