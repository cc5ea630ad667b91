#!/usr/bin/python3
"""Where a plan's time goes (issue 20, bench stage `profile`): folds a `perf record` of
`am_bench_planner --suite profile` into the planner's pipeline stages.

    perf_profile.py --scene S1 --timing data/profile_s1.json --perf-data data/profile_s1.perf >> rows

Reads `perf report --stdio --no-children --sort dso,symbol` (self time per symbol) and assigns
each symbol to the first bucket whose pattern matches (BUCKETS, top to bottom): the share of
the samples per bucket, the top symbols, and the tool's own median stage timings. Prints one
JSON object."""
import argparse
import json
import re
import subprocess
import sys

# (bucket, regex on "dso symbol"), first match wins. The NLP's own evaluation is split by the
# function the sample's symbol belongs to (inlined Eigen code counts where it was inlined).
BUCKETS = [
    ("slsqp (NLopt: the QP, line search, BFGS update)", r"libnlopt|slsqp|nlopt_|\blsq|\bnnls|\bhfti|\bldp\b|\blsei"),
    ("nlp: dense check (verification samples)", r"CoupledNlp::denseCheck"),
    ("nlp: spline evaluation and its gradients (update, channel)", r"CoupledNlp::(update|channel)|Minco|minco"),
    ("nlp: constraint rows and their gradients",
     r"CoupledNlp::(sampleRows|terminalRows|envelopeRow|limitRow|limitGradient|rowGradients|rowKind|rowsPerSample|"
     r"endPosition)"),
    ("nlp: objective and its gradient", r"CoupledNlp::(cost|headingCost)"),
    ("nlp: other (set-up, bases, decoding)", r"CoupledNlp|NlpSetup|planner_nlp|Slsqp|slsqpSolve|Basis|basis"),
    ("end configuration", r"EndChooser|EndCandidate|endConfig|EndConfig|end_config"),
    ("time allocation", r"trapezoidal|SegmentTimes|timeAllocation|TimeAllocation"),
    ("corridor: path search", r"Jps|jps|ompl|Rrt|astar|AStar|searchPath|PathSearch"),
    ("corridor: decomposition", r"Polyhedron|grow|Corridor|Ellipsoid|inflate|VoxelGrid|halfSpace"),
    ("audit (exact hull checks)", r"TrajectoryAudit|audit|Audit|HullSeparation|hullBox|hullIntersects|hullMap"),
    ("trajectory evaluation", r"PiecewisePolynomial|Polynomial|CoupledTrajectory|sample|attitude|robotHull|armForward"),
    ("octomap", r"liboctomap|octomap::"),
    ("libm (sin, cos, pow)", r"libm\b|libm\.so|__sincos|__ieee754|__pow|__exp|__sin|__cos|__atan|__log"),
    ("memory (malloc, free, copies)", r"malloc|free\b|_int_free|_int_malloc|operator new|operator delete|memcpy|memset|memmove|cfree"),
    ("Eigen (not inlined)", r"Eigen::"),
    ("process start (loader, kernel)", r"\[kernel|_dl_|ld-linux|do_lookup|\[k\]"),
]
LINE = re.compile(r"^\s*([0-9.]+)%\s+(\S+)\s+\[(.)\]\s+(.*?)\s*$")


def perf_rows(perf_data):
    out = subprocess.run(["perf", "report", "-i", perf_data, "--stdio", "--no-children", "--sort", "dso,symbol",
                          "--percent-limit", "0"], capture_output=True, text=True, check=True).stdout
    rows, samples = [], 0
    for line in out.splitlines():
        m = re.match(r"^# Samples: ([0-9.]+)([KM]?)", line)
        if m:
            samples = int(float(m.group(1)) * {"": 1, "K": 1000, "M": 1000000}[m.group(2)])
        if line.startswith("#"):
            continue
        m = LINE.match(line)
        if m:
            rows.append((float(m.group(1)), m.group(2), m.group(3), m.group(4)))
    return rows, samples


def short_symbol(symbol):
    """The symbol without perf's trailing columns, argument lists and template arguments."""
    s = re.split(r"\s{2,}", symbol.strip())[0].replace("(anonymous namespace)", "{anon}")
    s = re.sub(r"\(.*", "", s)
    while re.search(r"<[^<>]*>", s):
        s = re.sub(r"<[^<>]*>", "", s)
    return s[:90]


def bucket_of(dso, kind, symbol):
    text = "%s %s%s" % (dso, "[k] " if kind == "k" else "", symbol)
    for name, pattern in BUCKETS:
        if re.search(pattern, text):
            return name
    return "other"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--timing", required=True, help="am_bench_planner --suite profile output")
    ap.add_argument("--perf-data", required=True)
    ap.add_argument("--top", type=int, default=8)
    a = ap.parse_args(argv)
    with open(a.timing) as f:
        timing = json.load(f)
    rows, samples = perf_rows(a.perf_data)
    buckets = {name: 0.0 for name, _ in BUCKETS}
    buckets["other"] = 0.0
    for pct, dso, kind, sym in rows:
        buckets[bucket_of(dso, kind, sym)] += pct
    top = [{"pct": round(p, 2), "symbol": short_symbol(s), "dso": d.split("/")[-1]}
           for p, d, _, s in sorted(rows, reverse=True)[:a.top]]
    print(json.dumps({"scene": a.scene, "timing": timing, "perf_samples": samples,
                      "buckets_pct": {k: round(v, 2) for k, v in buckets.items()}, "top_symbols": top}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
