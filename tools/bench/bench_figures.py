"""The PNG figures of docs/RESULTS.md (matplotlib, Agg backend), from the stage results and
the stage data in <bench-out>/data/:
  <scenario>_<envelope>.csv            am_plan --csv (t, x, y, z, vx, ..., ee_dz)
  <scenario>_<envelope>.geometry.json  am_plan --geometry (bounds, boxes, corridor A v <= b,
                                       path, limits, world hull vertices at several instants)
  closed_loop_<scenario>.json          tools/bench/closed_loop.py's recording
make_all() returns {section key: [{file, caption}]}; a figure whose data is missing is skipped.
"""
import csv
import itertools
import json
import math
from pathlib import Path

import numpy as np

SCENARIO_TITLE = {"s1": "Scenario 1", "s2a": "Scenario 2-A", "s2b": "Scenario 2-B"}
SECTION_OF = {"s1": "table1", "s2a": "table2", "s2b": "s2b"}
ENV_COLOUR = {"polyhedron": "tab:blue", "sphere": "tab:orange"}


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import mpl_toolkits.mplot3d  # noqa: F401  registers the "3d" projection (matplotlib < 3.2)
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "legend.fontsize": 8, "figure.dpi": 110})
    return plt


def save(plt, fig, out):
    """Lays out, writes and closes a figure; returns its file name."""
    fig.tight_layout()
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out.name


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]} if rows else None


# ------------------------------------------------------------------ geometry

def polytope_vertices(A, b, tol=1e-7):
    """Vertices of {v | A v <= b} (bounded) by intersecting every plane triple."""
    A, b = np.asarray(A, float), np.asarray(b, float)
    verts = []
    for i, j, k in itertools.combinations(range(len(b)), 3):
        M = A[[i, j, k]]
        if abs(np.linalg.det(M)) < 1e-9:
            continue
        v = np.linalg.solve(M, b[[i, j, k]])
        if np.all(A @ v <= b + tol):
            if not any(np.linalg.norm(v - w) < 1e-6 for w in verts):
                verts.append(v)
    return np.array(verts)


def hull2d(points):
    """Convex hull (counter-clockwise) of 2-D points, monotone chain."""
    pts = sorted(set((round(float(p[0]), 9), round(float(p[1]), 9)) for p in points))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def polytope_faces(A, b, verts, tol=1e-6):
    """Face polygons (ordered vertex lists) of a polytope for 3-D drawing."""
    faces = []
    for n, d in zip(np.asarray(A, float), np.asarray(b, float)):
        on = [v for v in verts if abs(n @ v - d) < tol * max(1.0, abs(d)) + 1e-6]
        if len(on) < 3:
            continue
        on = np.array(on)
        c = on.mean(axis=0)
        u = on[0] - c
        u /= np.linalg.norm(u) or 1.0
        w = np.cross(n, u)
        ang = np.arctan2((on - c) @ w, (on - c) @ u)
        faces.append(on[np.argsort(ang)])
    return faces


def box_vertices(box):
    lo, hi = np.array(box["min"], float), np.array(box["max"], float)
    c, h = 0.5 * (lo + hi), 0.5 * (hi - lo)
    cy, sy = math.cos(box.get("yaw", 0.0)), math.sin(box.get("yaw", 0.0))
    R = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return np.array([c + R @ (h * np.array(s)) for s in itertools.product((-1, 1), repeat=3)])


def box_faces(box):
    v = box_vertices(box)  # index bits: x (4), y (2), z (1)
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [v[list(q)] for q in quads]


def clip_box(lo, hi, b):
    """A box clipped to the map bounds for drawing (obstacles reach below the floor)."""
    return np.maximum(lo, b[0]), np.minimum(hi, b[1])


# ------------------------------------------------------------------ scene figure

VIEWS = [("top view", 0, 1, "x (m)", "y (m)"), ("side view", 0, 2, "x (m)", "z (m)")]


def draw_scene_2d(ax, geo, traj, view, show_legend):
    title, i, j, xl, yl = view
    bmin, bmax = np.array(geo["bounds"]["min"]), np.array(geo["bounds"]["max"])
    for poly in geo["corridor"]:
        v = polytope_vertices(poly["A"], poly["b"])
        if len(v) >= 3:
            h = hull2d(v[:, [i, j]])
            ax.fill(h[:, 0], h[:, 1], color="tab:green", alpha=0.07, lw=0)
            ax.plot(np.r_[h[:, 0], h[0, 0]], np.r_[h[:, 1], h[0, 1]], color="tab:green", lw=0.6, alpha=0.6)
    for k, box in enumerate(geo["boxes"]):
        v = box_vertices(box)
        v = np.clip(v, bmin, bmax)
        h = hull2d(v[:, [i, j]])
        ax.fill(h[:, 0], h[:, 1], color="0.45", alpha=0.85, lw=0, label="obstacle" if k == 0 else None)
    ax.plot([], [], color="tab:green", lw=0.8, label="corridor polyhedra")
    if traj is not None:
        ax.plot(traj[["x", "y", "z"][i]], traj[["x", "y", "z"][j]], color="tab:blue", lw=1.4, label="multirotor path")
        ax.plot(traj[["ee_x", "ee_y", "ee_z"][i]], traj[["ee_x", "ee_y", "ee_z"][j]], color="tab:red", lw=1.2,
                ls="--", label="end-effector path")
    for k, s in enumerate(geo["snapshots"]):
        hv = np.array(s["hull"])
        h = hull2d(hv[:, [i, j]])
        ax.fill(h[:, 0], h[:, 1], facecolor="none", edgecolor="purple", lw=0.9,
                label="robot hull (6 instants)" if k == 0 else None)
        if geo.get("envelope") == "sphere":
            c = np.array(s["position"])
            ax.add_patch(_plt().Circle((c[i], c[j]), geo["sphere_radius_m"], fill=False, ls=":", color="tab:orange",
                                       lw=0.9, label="sphere envelope" if k == 0 else None))
    g = geo["goal"]
    ax.plot(g[i], g[j], marker="*", color="k", ms=9, ls="none", label="end-effector goal")
    ax.set_xlim(bmin[i], bmax[i])
    ax.set_ylim(bmin[j], bmax[j])
    ax.set_aspect("equal")
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if show_legend:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)


def draw_scene_3d(ax, geo, traj):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    bmin, bmax = np.array(geo["bounds"]["min"]), np.array(geo["bounds"]["max"])
    for box in geo["boxes"]:
        faces = [np.clip(f, bmin, bmax) for f in box_faces(box)]
        ax.add_collection3d(Poly3DCollection(faces, facecolor="0.5", edgecolor="0.3", alpha=0.35, lw=0.3))
    for poly in geo["corridor"]:
        v = polytope_vertices(poly["A"], poly["b"])
        if len(v) >= 4:
            ax.add_collection3d(Poly3DCollection(polytope_faces(poly["A"], poly["b"], v), facecolor="tab:green",
                                                 edgecolor="tab:green", alpha=0.05, lw=0.3))
    if traj is not None:
        ax.plot(traj["x"], traj["y"], traj["z"], color="tab:blue", lw=1.4)
        ax.plot(traj["ee_x"], traj["ee_y"], traj["ee_z"], color="tab:red", lw=1.2, ls="--")
    for s in geo["snapshots"]:
        hv = np.array(s["hull"])
        nb = s["body_vertex_count"]
        c = np.array(s["position"])
        for a, b in ((0, 1), (2, 3)):  # rotor arms
            if b < nb:
                ax.plot(*np.c_[hv[a], hv[b]], color="purple", lw=1.0)
        arm = np.r_[[c], hv[nb:nb + 3]]  # CoM, shoulder, elbow, end-effector
        ax.plot(arm[:, 0], arm[:, 1], arm[:, 2], color="purple", lw=1.4)
    g = geo["goal"]
    ax.scatter([g[0]], [g[1]], [g[2]], marker="*", color="k", s=60)
    ax.set_xlim(bmin[0], bmax[0])
    ax.set_ylim(bmin[1], bmax[1])
    ax.set_zlim(bmin[2], bmax[2])
    if hasattr(ax, "set_box_aspect"):
        ax.set_box_aspect(tuple(bmax - bmin))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=28, azim=-60)


def fig_scene(scenario, data, out):
    envs = [e for e in ("polyhedron", "sphere") if (data / f"{scenario}_{e}.geometry.json").exists()]
    if not envs:
        return None
    plt = _plt()
    fig = plt.figure(figsize=(13.5, 4.4 * len(envs)))
    for r, env in enumerate(envs):
        geo = json.load(open(data / f"{scenario}_{env}.geometry.json"))
        csvp = data / f"{scenario}_{env}.csv"
        traj = read_csv(csvp) if csvp.exists() and geo["snapshots"] else None
        ax = fig.add_subplot(len(envs), 3, 3 * r + 1, projection="3d")
        draw_scene_3d(ax, geo, traj)
        ax.set_title(f"{env} envelope" + ("" if traj is not None else " — no plan") + ": 3-D view\n"
                     "(robot: rotor arms + arm links)", color=ENV_COLOUR[env], fontweight="bold")
        for c, view in enumerate(VIEWS):
            draw_scene_2d(fig.add_subplot(len(envs), 3, 3 * r + 2 + c), geo, traj, view, show_legend=(c == 1))
    fig.suptitle(f"{SCENARIO_TITLE.get(scenario, scenario)}: corridor, paths and robot hull, polyhedron vs sphere envelope")
    return save(plt, fig, out)


def fig_profiles(scenario, data, out):
    csvp, geop = data / f"{scenario}_polyhedron.csv", data / f"{scenario}_polyhedron.geometry.json"
    if not csvp.exists() or not geop.exists():
        return None
    tr, lim = read_csv(csvp), json.load(open(geop))["limits"]
    plt = _plt()
    fig, axs = plt.subplots(3, 2, figsize=(11, 8.5), sharex=True)
    t = tr["t"]
    axis_c = ["tab:red", "tab:green", "tab:blue"]

    def limits(ax, values, label):
        """±limit lines: one black pair when every axis shares it, else one per axis colour."""
        same = all(abs(v - values[0]) < 1e-12 for v in values)
        for k, v in enumerate(values[:1] if same else values):
            c = "k" if same else axis_c[k]
            ax.axhline(v, color=c, ls="--", lw=0.8, label=label if same else f"{label} ({'xyz'[k]})")
            ax.axhline(-v, color=c, ls="--", lw=0.8)

    for k, a in enumerate("xyz"):
        axs[0, 0].plot(t, tr["v" + a], color=axis_c[k], label=f"v_{a}")
        axs[0, 1].plot(t, tr["a" + a], color=axis_c[k], label=f"a_{a}")
    limits(axs[0, 0], lim["v_max"], "±v_max")
    limits(axs[0, 1], lim["a_max"], "±a_max")
    axs[0, 0].set_ylabel("velocity (m/s)")
    axs[0, 1].set_ylabel("acceleration (m/s²)")
    axs[1, 0].plot(t, tr["yaw_rate"], color="tab:purple", label="yaw rate")
    limits(axs[1, 0], [lim["yaw_rate_max"]], "±yaw-rate limit")
    axs[1, 0].set_ylabel("yaw rate (rad/s)")
    for k in range(2):
        axs[1, 1].plot(t, tr[f"theta{k + 1}"], color=axis_c[k], label=f"θ{k + 1}")
        axs[1, 1].axhline(lim["joint_min"][k], color=axis_c[k], ls=":", lw=0.8, label=f"θ{k + 1} limits")
        axs[1, 1].axhline(lim["joint_max"][k], color=axis_c[k], ls=":", lw=0.8)
        axs[2, 0].plot(t, tr[f"theta{k + 1}_rate"], color=axis_c[k], label=f"θ{k + 1} rate")
    axs[1, 1].set_ylabel("joint angle (rad)")
    limits(axs[2, 0], lim["joint_rate_max"], "±joint-rate limit")
    axs[2, 0].set_ylabel("joint rate (rad/s)")
    g = np.array(json.load(open(geop))["goal"])
    dist = np.linalg.norm(np.c_[tr["ee_x"], tr["ee_y"], tr["ee_z"]] - g, axis=1)
    axs[2, 1].plot(t, dist, color="tab:red", label="|x_e − x_ed|")
    axs[2, 1].set_ylabel("end-effector distance to goal (m)")
    for ax in axs.flat:
        ax.grid(alpha=0.3)
        ax.legend(loc="best", ncol=2)
    for ax in axs[2]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{SCENARIO_TITLE.get(scenario, scenario)}, polyhedron envelope: time profiles with their limits "
                 "(dashed: velocity, acceleration and rate limits; dotted: joint angle limits)")
    return save(plt, fig, out)


def fig_table4(rows, ref, out):
    ok = [r for r in rows if r.get("status") == "success"]
    if len(ok) < 2:
        return None
    plt = _plt()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    l4 = [r["l4"] for r in ok]
    a1.semilogx(l4, [r["T"] for r in ok], "o-", color="tab:blue", label="this project")
    paper = (ref.get("paper") or {}).get("table4") or []
    if paper:
        a1.semilogx([p["l4"] for p in paper], [p["T"] for p in paper], "s--", color="0.4",
                    label="paper (measured elsewhere)")
    a1.set_xlabel("time weight l4 (falling to the right)")
    a1.set_ylabel("arrival time T (s)")
    a1.set_title("T against l4 (S2-A)")
    a1.invert_xaxis()
    a1.grid(alpha=0.3, which="both")
    a1.legend()
    for k, lab, c in (("C_x", "C_x (m²/s⁵)", "tab:red"), ("C_psi", "C_ψ (rad²/s)", "tab:purple"),
                      ("C_theta", "C_θ (rad²/s)", "tab:green")):
        vals = [r[k] for r in ok]
        if all(v > 0 for v in vals):
            a2.loglog(l4, vals, "o-", color=c, label=lab)
    a2.set_xlabel("time weight l4 (falling to the right)")
    a2.set_ylabel("cost integral (unweighted)")
    a2.set_title("actuation costs against l4 (S2-A)")
    a2.invert_xaxis()
    a2.grid(alpha=0.3, which="both")
    a2.legend()
    return save(plt, fig, out)


def fig_scaling(rows, out):
    ok = sorted((r for r in rows if r.get("status") == "success"), key=lambda r: r["polyhedra"])
    if len(ok) < 2:
        return None
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4.2))
    n = [r["polyhedra"] for r in ok]
    ax.plot(n, [r["ms_median"] for r in ok], "o-", color="tab:blue", label="median total")
    ax.plot(n, [r["ms_p95"] for r in ok], "v:", color="tab:blue", alpha=0.7, label="p95 total")
    ax.plot(n, [r["ms_nlp_median"] for r in ok], "s--", color="tab:red", alpha=0.8, label="median NLP")
    ax.plot(n, [r["ms_corridor_median"] for r in ok], "^--", color="tab:green", alpha=0.8, label="median corridor")
    failed = [r for r in rows if r.get("status") != "success"]
    if failed:
        ax.plot([r["polyhedra"] for r in failed], [r["ms_median"] for r in failed], "x", color="k", ms=8,
                label="no plan (" + ", ".join(sorted(set(r["status"] for r in failed))) + "): time spent")
    ax.set_yscale("log")
    ax.set_xlabel("corridor polyhedra")
    ax.set_ylabel("planning time (ms, log scale)")
    ax.set_title("Planning time against the corridor size (generated slaloms)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    return save(plt, fig, out)


def fig_closed_loop(scenario, data, out):
    p = data / f"closed_loop_{scenario}.json"
    if not p.exists():
        return None
    rec = json.load(open(p))
    if not rec.get("planned") or not rec.get("flown"):
        return None
    plt = _plt()
    fig = plt.figure(figsize=(12, 4.2))
    pl, fl = np.array(rec["planned"]), np.array(rec["flown"])  # rows: t, ee x, y, z
    for c, (i, j, xl, yl) in enumerate(((1, 2, "x (m)", "y (m)"), (1, 3, "x (m)", "z (m)"))):
        ax = fig.add_subplot(1, 3, c + 1)
        ax.plot(pl[:, i], pl[:, j], color="tab:blue", lw=1.5, label="planned end-effector")
        ax.plot(fl[:, i], fl[:, j], color="tab:red", lw=1.0, ls="--", label="flown end-effector")
        g = rec["goal"]
        ax.plot(g[i - 1], g[j - 1], "k*", ms=9, label="goal")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(("top" if c == 0 else "side") + " view")
        ax.grid(alpha=0.3)
        if c == 0:
            ax.legend(loc="best")
    ax = fig.add_subplot(1, 3, 3)
    err = np.array(rec["tracking_error"])  # rows: t, error at the same time (m), distance to the planned path (m)
    ax.plot(err[:, 0], 100 * err[:, 1], color="tab:red", label="|flown − planned| at the same time")
    if err.shape[1] > 2:
        ax.plot(err[:, 0], 100 * err[:, 2], color="tab:blue", ls="--", label="distance to the planned path")
    ax.axvline(rec["T"], color="k", ls="--", lw=0.8, label="planned arrival T")
    ax.set_xlabel("time since trajectory start (s)")
    ax.set_ylabel("end-effector error (cm)")
    ax.set_title("tracking error (along-track lag vs path deviation)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    fig.suptitle(f"{SCENARIO_TITLE.get(scenario, scenario)} closed loop (nodelets + simulator): planned vs flown")
    return save(plt, fig, out)


def make_all(results, ref, data, figdir):
    data, figdir = Path(data), Path(figdir)
    figs = {}

    def add(section, name, caption):
        if name:
            figs.setdefault(section, []).append({"file": name, "caption": caption})

    for sc in ("s1", "s2a", "s2b"):
        sec = SECTION_OF[sc]
        if sec not in results:
            continue
        if sc == "s2b" and "table2" in results:
            sec = "table2"  # S2-B's rows live in Table II
        add(sec, fig_scene(sc, data, figdir / f"{sc}_scene.png"),
            f"{SCENARIO_TITLE[sc]}: 3-D, top and side views with obstacles (grey), corridor (green), multirotor (blue) "
            "and end-effector (red dashed) paths and the robot hull at 6 instants; top row polyhedron, bottom row sphere")
        add(sec, fig_profiles(sc, data, figdir / f"{sc}_profiles.png"),
            f"{SCENARIO_TITLE[sc]} (polyhedron): velocity and acceleration per axis, yaw rate, joint angles and rates "
            "with their limits")
    if isinstance(results.get("table4"), list):
        add("table4", fig_table4(results["table4"], ref, figdir / "table4_sweep.png"),
            "Table IV sweep: T and the actuation costs against l4 (S2-A), with the paper's T")
    if isinstance(results.get("scaling"), list):
        add("scaling", fig_scaling(results["scaling"], figdir / "scaling.png"),
            "Planning time (median, p95) against the number of corridor polyhedra")
    if isinstance(results.get("closed_loop"), dict):
        for sc in ("s1", "s2a"):
            add("closed_loop", fig_closed_loop(sc, data, figdir / f"closed_loop_{sc}.png"),
                f"{SCENARIO_TITLE[sc]} closed loop: planned vs flown end-effector path and tracking error")
    return figs
