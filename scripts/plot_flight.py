#!/usr/bin/env python3
"""Plots of one uav_sim run: reads LOG_DIR/log.csv (and summary.json), writes PNGs into
LOG_DIR/plots/ and prints the path of each.

    scripts/plot_flight.py LOG_DIR [--scenario FILE]

Frames: the log is NED (x north, y east, z down). Plots show altitude = -z, and the top and
3D views put east on the horizontal axis and north on the vertical one (a map). Obstacles come
from the scenario file (--scenario, or the data/ file named like the summary's scenario);
LOG_DIR/map_voxels.csv and LOG_DIR/lidar_hits.csv (columns x_m, y_m, z_m) are drawn on the top
view when present. Needs numpy and matplotlib; PyYAML for the obstacles (skipped without it).
Then writes the interactive viewer, LOG_DIR/plots/viewer.html (scripts/flight_viewer.py).
"""

import argparse
import csv
import json
import math
import os
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

def _data_dir():
    """Scenarios and meshes: $GEOFLIGHT_DATA_DIR, the source tree's data/ (this script in
    scripts/), or the install's share/geoflight/ (this script installed next to the data)."""
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.environ.get("GEOFLIGHT_DATA_DIR"), os.path.join(os.path.dirname(here), "data"), here):
        if d and os.path.isdir(os.path.join(d, "meshes")):
            return d
    return os.path.join(os.path.dirname(here), "data")


DATA_DIR = _data_dir()
AXES = ("x", "y", "z")
AXIS_LABEL = {"x": "x (north)", "y": "y (east)", "z": "z (down)"}
COLORS = {"x": "tab:red", "y": "tab:green", "z": "tab:blue", "norm": "black"}
STYLES = {"x": "-", "y": "--", "z": "-"}  # y dashed: equal x and y curves stay visible
BODY_LABEL = {"x": "x_b (roll)", "y": "y_b (pitch)", "z": "z_b (yaw)"}
OBSTACLE_COLOR = "silver"
OBSTACLE_EDGE = "dimgray"


# ---- input ---------------------------------------------------------------------------------

def read_log(path):
    """log.csv -> dict column name -> numpy array (floats)."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        rows = [r for r in reader if r]
    if not rows:
        print(f"plot_flight: {path}: no data rows", file=sys.stderr)
        sys.exit(2)
    data = np.array(rows, dtype=float)
    return {name: data[:, i] for i, name in enumerate(header)}


def read_points(path):
    """A CSV of points with columns x_m, y_m, z_m (header required) -> N x 3 array, or None."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows:
        return None
    header = [h.strip() for h in rows[0]]
    cols = [header.index(c) for c in ("x_m", "y_m", "z_m")] if {"x_m", "y_m", "z_m"} <= set(header) else None
    if cols is None:
        print(f"plot_flight: {path}: no x_m, y_m, z_m columns: not drawn", file=sys.stderr)
        return None
    return np.array([[float(r[i]) for i in cols] for r in rows[1:]], dtype=float).reshape(-1, 3)


def find_scenario(log_dir, summary, given):
    if given:
        return given if os.path.isfile(given) else os.path.join(DATA_DIR, given)
    name = (summary or {}).get("scenario")
    if not name:
        return None
    candidate = os.path.join(DATA_DIR, name + ".yaml")
    if os.path.isfile(candidate):
        return candidate
    try:  # a file whose `name:` differs from its file name
        import yaml
        for f in sorted(os.listdir(DATA_DIR)):
            if f.endswith(".yaml"):
                with open(os.path.join(DATA_DIR, f)) as fh:
                    doc = yaml.safe_load(fh) or {}
                if doc.get("name") == name:
                    return os.path.join(DATA_DIR, f)
    except ImportError:
        pass
    return None


def load_scenario(path):
    if not path:
        return {}
    try:
        import yaml
    except ImportError:
        print("plot_flight: PyYAML not installed (apt install python3-yaml): obstacles not drawn",
              file=sys.stderr)
        return {}
    with open(path) as f:
        return yaml.safe_load(f) or {}


# ---- obstacle geometry (world NED, as the loader builds it) ---------------------------------

def rot_ypr(yaw_deg, pitch_deg, roll_deg):
    """R = Rz(yaw) Ry(pitch) Rx(roll), box/mesh frame to world."""
    y, p, r = (math.radians(a) for a in (yaw_deg, pitch_deg, roll_deg))
    cz, sz, cy, sy, cx, sx = math.cos(y), math.sin(y), math.cos(p), math.sin(p), math.cos(r), math.sin(r)
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return Rz @ Ry @ Rx


def resolve_mesh(file, scenario_path):
    candidates = [file]
    if scenario_path:
        candidates.append(os.path.join(os.path.dirname(scenario_path), file))
    candidates += [os.path.join(DATA_DIR, file), os.path.join(DATA_DIR, "meshes", file)]
    for c in candidates:
        if os.path.isfile(c):
            return c
    return None


def read_mesh(path):
    """OBJ (v/f, polygons fanned) or STL (binary or ASCII) -> (vertices N x 3, triangles M x 3)."""
    if path.lower().endswith(".stl"):
        with open(path, "rb") as f:
            blob = f.read()
        n = struct.unpack_from("<I", blob, 80)[0] if len(blob) >= 84 else 0
        if len(blob) == 84 + 50 * n:
            tris = [struct.unpack_from("<9f", blob, 84 + 50 * i + 12) for i in range(n)]
            verts = np.array(tris, dtype=float).reshape(-1, 3)
        else:
            words = blob.decode("ascii", "replace").split()
            verts = np.array([[float(words[i + 1]), float(words[i + 2]), float(words[i + 3])]
                              for i, w in enumerate(words) if w == "vertex"], dtype=float)
        return verts, np.arange(len(verts)).reshape(-1, 3)
    verts, tris = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                verts.append([float(v) for v in parts[1:4]])
            elif parts[0] == "f":
                idx = []
                for p in parts[1:]:
                    i = int(p.split("/")[0])
                    idx.append(i - 1 if i > 0 else len(verts) + i)
                tris += [[idx[0], idx[k], idx[k + 1]] for k in range(1, len(idx) - 1)]
    return np.array(verts, dtype=float).reshape(-1, 3), np.array(tris, dtype=int).reshape(-1, 3)


def obstacles_from(scenario, scenario_path):
    """Each obstacle as a dict: kind, name, and its world geometry (NED)."""
    out = []
    for i, o in enumerate(scenario.get("obstacles") or []):
        kind = o.get("type")
        name = o.get("name") or f"{kind} {i}"
        if kind == "cylinder":
            x, y = o["center_m"]
            out.append(dict(kind=kind, name=name, x=float(x), y=float(y), r=float(o["radius_m"]),
                            h=float(o["height_m"]), base_z=float(o.get("base_z_m", 0.0))))
        elif kind == "box":
            c = np.array(o["center_m"], dtype=float)
            half = 0.5 * np.array(o["size_m"], dtype=float)
            R = rot_ypr(*(o.get("yaw_pitch_roll_deg") or [0, 0, 0]))
            signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
            corners = c + (signs * half) @ R.T
            edges = [(a, b) for a in range(8) for b in range(a + 1, 8)
                     if np.count_nonzero(signs[a] != signs[b]) == 1]
            out.append(dict(kind=kind, name=name, corners=corners, edges=edges))
        elif kind == "mesh":
            path = resolve_mesh(o.get("file", ""), scenario_path)
            if not path:
                print(f"plot_flight: mesh '{o.get('file')}' not found: not drawn", file=sys.stderr)
                continue
            v, t = read_mesh(path)
            R = rot_ypr(*(o.get("yaw_pitch_roll_deg") or [0, 0, 0]))
            v = np.array(o.get("position_m") or [0, 0, 0], dtype=float) + (float(o.get("scale", 1.0)) * v) @ R.T
            out.append(dict(kind=kind, name=name, vertices=v, triangles=t))
    return out


def obstacle_extent(obstacles):
    """(x, y, altitude) points spanning every obstacle, for the axis limits."""
    pts = []
    for o in obstacles:
        if o["kind"] == "cylinder":
            for dx, dy in ((-1, -1), (1, 1)):
                pts.append((o["x"] + dx * o["r"], o["y"] + dy * o["r"], -o["base_z"]))
            pts.append((o["x"], o["y"], -(o["base_z"] - o["h"])))
        elif o["kind"] == "box":
            pts += [(c[0], c[1], -c[2]) for c in o["corners"]]
        else:
            pts += [(c[0], c[1], -c[2]) for c in o["vertices"]]
    return np.array(pts, dtype=float).reshape(-1, 3)


# ---- figures -------------------------------------------------------------------------------

def convex_hull(points):
    """2D convex hull (monotone chain) of an N x 2 array, counter-clockwise."""
    pts = sorted(map(tuple, points))
    if len(pts) < 3:
        return np.array(pts)

    def half(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (p[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(p)
        return h[:-1]
    return np.array(half(pts) + half(reversed(pts)))


def has(log, *cols):
    return all(c in log for c in cols)


def vec(log, fmt):
    return [log[fmt.format(a)] for a in AXES]


def plot_xyz(ax, t, comps, unit, title, norm=False, labels=AXIS_LABEL, clip=False):
    for a, c in zip(AXES, comps):
        ax.plot(t, c, STYLES[a], color=COLORS[a], lw=1.2, label=labels[a])
    n = np.sqrt(sum(c * c for c in comps))
    if norm:
        ax.plot(t, n, "-", color=COLORS["norm"], lw=1.0, label="norm")
    if clip:  # a spike on contact (eq. 20 grows like 1/eta^4) would flatten everything else
        typical = np.nanpercentile(n, 98) if len(n) else 0.0
        peak = np.nanmax(n) if len(n) else 0.0
        if typical > 0 and peak > 10 * typical:
            ax.set_ylim(-1.5 * typical, 1.5 * typical)
            title += f"  [y clipped; peak |.| = {peak:.3g}]"
    ax.set_ylabel(unit)
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)


def finish(fig, axes, path, suptitle):
    for ax in axes:
        # "best" scans every point for overlaps: seconds for a long log.
        ax.legend(fontsize=8, loc="best" if len(ax.lines) * len(ax.lines[0].get_xdata()) < 20000 else "upper right")
    axes[-1].set_xlabel("time t (s)")
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def fig_desired(log, out, tag):
    t = log["t_s"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    for a, c in zip(AXES, vec(log, "p_{}_m")):
        axes[0].plot(t, c, "-", color=COLORS[a], lw=4.0, alpha=0.25)
    plot_xyz(axes[0], t, vec(log, "pd_{}_m"), "position (m)", "desired position p_d (wide pale band: flown p)")
    plot_xyz(axes[1], t, vec(log, "vd_{}_mps"), "velocity (m/s)", "desired velocity v_d")
    plot_xyz(axes[2], t, vec(log, "ad_{}_mps2"), "acceleration (m/s²)", "desired acceleration a_d")
    finish(fig, axes, os.path.join(out, "desired_trajectory.png"),
           f"{tag}: desired trajectory values (world NED)")


def fig_apf(log, out, tag):
    if not has(log, "F_att_x", "F_rep_x", "F_tot_x"):
        return
    t = log["t_s"]
    rows = 4 if "clearance_m" in log else 3
    fig, axes = plt.subplots(rows, 1, figsize=(10, 2.6 * rows + 1), sharex=True)
    unit = "force (m/s, a velocity)"
    plot_xyz(axes[0], t, vec(log, "F_att_{}"), unit, "attractive force F_att (eq. 18)", norm=True, clip=True)
    plot_xyz(axes[1], t, vec(log, "F_rep_{}"), unit, "repulsive force F_rep = Σ f_r,i (eq. 20)", norm=True, clip=True)
    plot_xyz(axes[2], t, vec(log, "F_tot_{}"), unit, "total force F_tot (eq. 22)", norm=True, clip=True)
    if rows == 4:
        c = np.where(log["clearance_m"] < 0, np.nan, log["clearance_m"])
        axes[3].plot(t, c, color="black", lw=1.2, label="clearance")
        axes[3].axhline(0.0, color="tab:red", lw=0.8, ls="--", label="contact")
        axes[3].set_ylabel("clearance (m)")
        axes[3].set_title("clearance of the vehicle sphere to the nearest obstacle", fontsize=10)
        axes[3].grid(True, alpha=0.3)
    finish(fig, axes, os.path.join(out, "apf_forces.png"), f"{tag}: APF forces (world NED; used as velocity commands)")


def fig_errors(log, out, tag):
    t = log["t_s"]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    plot_xyz(axes[0], t, vec(log, "e_p_{}_m"), "error (m)", "position tracking error e_p = p - p_d (eq. 9)", norm=True)
    plot_xyz(axes[1], t, vec(log, "e_R_{}"), "error (≈ rad)", "attitude tracking error e_R (eq. 10, body axes)",
             labels=BODY_LABEL)
    finish(fig, axes, os.path.join(out, "tracking_errors.png"), f"{tag}: tracking errors")


def fig_commands(log, out, tag, rotor_max):
    t = log["t_s"]
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), sharex=True)
    axes[0].plot(t, log["u_T_N"], color="black", lw=1.2, label="u_T")
    axes[0].set_ylabel("thrust (N)")
    axes[0].set_title("total thrust command u_T (along -z_b)", fontsize=10)
    axes[0].grid(True, alpha=0.3)
    tau_labels = {"x": "τ_x (roll)", "y": "τ_y (pitch)", "z": "τ_z (yaw)"}
    for a in AXES:
        axes[1].plot(t, log[f"tau_{a}_Nm"], STYLES[a], color=COLORS[a], lw=1.2, label=tau_labels[a])
    axes[1].set_ylabel("torque (N m)")
    axes[1].set_title("torque command τ (body FRD, eq. 13)", fontsize=10)
    axes[1].grid(True, alpha=0.3)
    for i, c in enumerate(("tab:red", "tab:green", "tab:blue", "tab:orange")):
        axes[2].plot(t, log[f"rotor_{i + 1}_radps"], color=c, lw=1.0, label=f"rotor {i + 1}")
    if rotor_max:
        axes[2].axhline(rotor_max, color="black", ls="--", lw=0.8, label=f"limit {rotor_max:g} rad/s")
    axes[2].set_ylabel("speed (rad/s)")
    axes[2].set_title("rotor speeds (plant state)", fontsize=10)
    axes[2].grid(True, alpha=0.3)
    finish(fig, axes, os.path.join(out, "commands.png"), f"{tag}: commands")


def fig_wrench(log, out, tag, summary):
    if not has(log, "f_e_hat_x_N", "tau_e_hat_x_Nm"):
        return
    t = log["t_s"]
    rows = 3 if "mass_hat_kg" in log else 2
    fig, axes = plt.subplots(rows, 1, figsize=(10, 3 * rows + 0.5), sharex=True)
    plot_xyz(axes[0], t, vec(log, "f_e_hat_{}_N"), "force (N)", "estimated external force f_e_hat (world NED)")
    plot_xyz(axes[1], t, vec(log, "tau_e_hat_{}_Nm"), "torque (N m)", "estimated external torque τ_e_hat (body FRD)",
             labels=BODY_LABEL)
    if rows == 3:
        axes[2].plot(t, log["mass_hat_kg"], color="black", lw=1.2, label="m + f_ez/g (eq. 27)")
        true_m = (summary or {}).get("true_mass_kg")
        if true_m:
            axes[2].axhline(true_m, color="tab:red", ls="--", lw=0.8, label=f"true mass {true_m:g} kg")
        axes[2].set_ylabel("mass (kg)")
        axes[2].set_title("mass estimate", fontsize=10)
        axes[2].grid(True, alpha=0.3)
        m = log["mass_hat_kg"][len(t) // 10:]  # the start-up transient would flatten the plot
        if true_m:
            m = np.append(m, true_m)
        lo, hi = np.nanmin(m), np.nanmax(m)
        pad = max(0.05 * (hi - lo), 0.01)
        axes[2].set_ylim(lo - pad, hi + pad)
    finish(fig, axes, os.path.join(out, "wrench_estimate.png"), f"{tag}: momentum-based wrench estimate")


def goals_of(scenario):
    m = scenario.get("mission") or {}
    if m.get("goals"):
        return np.array(m["goals"], dtype=float).reshape(-1, 3)
    if m.get("waypoints"):
        return np.array([w["position_m"] for w in m["waypoints"]], dtype=float)[1:].reshape(-1, 3)
    return np.zeros((0, 3))


def feature_edges(v, tris):
    """Mesh edges that are not inside a flat face: the wireframe that shows the shape."""
    normals = {}
    for tri in tris:
        n = np.cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]])
        n = n / (np.linalg.norm(n) or 1.0)
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            normals.setdefault((min(a, b), max(a, b)), []).append(n)
    return [e for e, ns in normals.items() if len(ns) != 2 or np.dot(ns[0], ns[1]) < 0.9998]


def draw_obstacles_3d(ax, obstacles):
    for o in obstacles:
        if o["kind"] == "cylinder":
            a = np.linspace(0, 2 * math.pi, 40)
            alt = np.array([-o["base_z"], -(o["base_z"] - o["h"])])
            A, H = np.meshgrid(a, alt)
            # east = y on the horizontal axis, north = x on the vertical one
            E = o["y"] + o["r"] * np.sin(A)
            N = o["x"] + o["r"] * np.cos(A)
            ax.plot_surface(E, N, H, color="gray", alpha=0.35, linewidth=0)
            for h in alt:
                ax.plot(o["y"] + o["r"] * np.sin(a), o["x"] + o["r"] * np.cos(a), np.full_like(a, h),
                        color=OBSTACLE_EDGE, lw=0.8)
        elif o["kind"] == "box":
            c = o["corners"]
            segs = [[(c[i][1], c[i][0], -c[i][2]), (c[j][1], c[j][0], -c[j][2])] for i, j in o["edges"]]
            ax.add_collection3d(Line3DCollection(segs, colors=OBSTACLE_EDGE, linewidths=1.0))
        else:
            v = o["vertices"]
            segs = [[(v[a][1], v[a][0], -v[a][2]), (v[b][1], v[b][0], -v[b][2])]
                    for a, b in feature_edges(v, o["triangles"])]
            ax.add_collection3d(Line3DCollection(segs, colors=OBSTACLE_EDGE, linewidths=0.6))


def fig_path_3d(log, out, tag, obstacles, goals, start):
    fig = plt.figure(figsize=(9, 8))
    ax = fig.add_subplot(projection="3d")
    draw_obstacles_3d(ax, obstacles)
    ax.plot(log["p_y_m"], log["p_x_m"], -log["p_z_m"], color="tab:blue", lw=2.0, label="flown p")
    ax.plot(log["pd_y_m"], log["pd_x_m"], -log["pd_z_m"], "--", color="tab:orange", lw=1.2, label="desired p_d")
    if len(goals):
        ax.scatter(goals[:, 1], goals[:, 0], -goals[:, 2], color="tab:red", marker="*", s=120, label="goal(s)")
    ax.scatter([start[1]], [start[0]], [-start[2]], color="tab:green", s=30, label="start")
    pts = [np.column_stack([log["p_y_m"], log["p_x_m"], -log["p_z_m"]]),
           np.column_stack([log["pd_y_m"], log["pd_x_m"], -log["pd_z_m"]])]
    ext = obstacle_extent(obstacles)
    if len(ext):
        pts.append(ext[:, [1, 0, 2]])
    if len(goals):
        pts.append(np.column_stack([goals[:, 1], goals[:, 0], -goals[:, 2]]))
    allp = np.vstack(pts)
    lo, hi = np.nanmin(allp, axis=0), np.nanmax(allp, axis=0)
    # East and north to the same scale (a map); altitude from the ground to the highest point,
    # its box stretched when it is flat so that climbs stay readable (the ticks give the scale).
    span = max(np.max(hi[:2] - lo[:2]), 1.0) * 1.05
    mid = 0.5 * (lo + hi)
    ax.set_xlim(mid[0] - span / 2, mid[0] + span / 2)
    ax.set_ylim(mid[1] - span / 2, mid[1] + span / 2)
    z_lo, z_hi = min(0.0, lo[2]), max(hi[2], lo[2] + 1.0) * 1.05
    ax.set_zlim(z_lo, z_hi)
    ax.set_box_aspect((1, 1, min(1.0, max(0.4, (z_hi - z_lo) / span))))
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_zlabel("altitude (m)")
    ax.set_title(f"{tag}: flown path and obstacles (3D; altitude = -z)")
    ax.legend(fontsize=8, loc="upper left")
    ax.view_init(elev=25, azim=-60)
    fig.tight_layout()
    path = os.path.join(out, "path_3d.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def fig_top_view(log, out, tag, obstacles, goals, start, log_dir):
    fig, ax = plt.subplots(figsize=(9, 8))
    ext = obstacle_extent(obstacles)
    span_pts = np.vstack([np.column_stack([log["p_x_m"], log["p_y_m"]]), ext[:, :2]]) if len(ext) else None
    view_span = np.max(np.ptp(span_pts, axis=0)) if span_pts is not None else 1.0
    for o in obstacles:  # opaque footprints, labelled with the height of their top
        if o["kind"] == "cylinder":
            ax.add_patch(Circle((o["y"], o["x"]), o["r"], facecolor=OBSTACLE_COLOR, edgecolor=OBSTACLE_EDGE))
            ctr, top, size = (o["x"], o["y"]), -(o["base_z"] - o["h"]), 2 * o["r"]
        elif o["kind"] == "box":
            c = o["corners"]
            ax.add_patch(Polygon(convex_hull(c[:, [1, 0]]), facecolor=OBSTACLE_COLOR, edgecolor=OBSTACLE_EDGE))
            ctr, top, size = c.mean(axis=0), -c[:, 2].min(), np.max(np.ptp(c[:, :2], axis=0))
        else:
            v, t = o["vertices"], o["triangles"]
            polys = [[(v[i][1], v[i][0]) for i in tri] for tri in t]
            ax.add_collection(PolyCollection(polys, facecolors=OBSTACLE_COLOR, edgecolors=OBSTACLE_COLOR,
                                             linewidths=0.5))
            ctr, top, size = 0.5 * (v.min(axis=0) + v.max(axis=0)), -v[:, 2].min(), np.max(np.ptp(v[:, :2], axis=0))
        if len(obstacles) > 10 and size < 0.06 * view_span:  # many small ones (parking blocks) would crowd it
            continue
        ax.annotate(f"{o['name']}\ntop {top:.1f} m", (ctr[1], ctr[0]), fontsize=7, ha="center", va="center")
    # Lidar hits under the map voxels; ground hits (a tilted planar lidar sweeps the ground
    # far away) are left out: they are not obstacles and would stretch the view.
    hits = read_points(os.path.join(log_dir, "lidar_hits.csv"))
    if hits is not None and len(hits):
        above = hits[hits[:, 2] < -0.05]
        ax.scatter(above[:, 1], above[:, 0], s=2, color="tab:cyan", alpha=0.6, zorder=2,
                   label=f"lidar hits ({len(above)}; {len(hits) - len(above)} ground hits not shown)")
    voxels = read_points(os.path.join(log_dir, "map_voxels.csv"))
    if voxels is not None and len(voxels):
        ax.scatter(voxels[:, 1], voxels[:, 0], s=1.5, marker="s", color="tab:purple", alpha=0.7, zorder=2.5,
                   label=f"occupied map voxels ({len(voxels)})")
    # The flown path coloured by altitude: a top view alone cannot tell passing over an obstacle
    # from passing through it.
    pts = np.column_stack([log["p_y_m"], log["p_x_m"]])
    alt = -log["p_z_m"]
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    lc = LineCollection(segs, cmap="viridis", linewidths=2.5, label="flown p (colour: altitude)", zorder=3)
    lc.set_array(0.5 * (alt[:-1] + alt[1:]))
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, shrink=0.8, pad=0.02).set_label("altitude of the flown path (m)")
    ax.plot(log["pd_y_m"], log["pd_x_m"], "--", color="black", lw=0.9, label="desired p_d", zorder=4)
    if len(goals):
        ax.scatter(goals[:, 1], goals[:, 0], color="tab:red", marker="*", s=140, zorder=5, label="goal(s)")
    ax.scatter([start[1]], [start[0]], color="tab:red", marker="o", facecolors="none", s=60, zorder=6,
               label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_title(f"{tag}: top view (north up, east right)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=3, frameon=False)
    fig.tight_layout()
    path = os.path.join(out, "top_view.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def rotor_limit(scenario):
    v = scenario.get("vehicle") or {}
    for src in (v.get("rotor") or {}, *(v.get("rotors") or [])):
        if "speed_max_radps" in src:
            return float(src["speed_max_radps"])
    return 838.0  # the ArDrone default (REFERENCE.md section 1)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log_dir", help="directory with log.csv (and summary.json), as written by uav_sim --out")
    ap.add_argument("--scenario", help="scenario YAML for the obstacles (default: data/<summary scenario>.yaml)")
    args = ap.parse_args(argv)

    log_path = os.path.join(args.log_dir, "log.csv")
    if not os.path.isfile(log_path):
        print(f"plot_flight: {log_path}: not found", file=sys.stderr)
        return 2
    log = read_log(log_path)
    summary = None
    sp = os.path.join(args.log_dir, "summary.json")
    if os.path.isfile(sp):
        with open(sp) as f:
            summary = json.load(f)
    scenario_path = find_scenario(args.log_dir, summary, args.scenario)
    if args.scenario and not (scenario_path and os.path.isfile(scenario_path)):
        print(f"plot_flight: scenario '{args.scenario}' not found", file=sys.stderr)
        return 2
    scenario = load_scenario(scenario_path)
    obstacles = obstacles_from(scenario, scenario_path)
    goals = goals_of(scenario)
    start = np.array([log["p_x_m"][0], log["p_y_m"][0], log["p_z_m"][0]])
    tag = (summary or {}).get("scenario") or scenario.get("name") or os.path.basename(os.path.abspath(args.log_dir))
    if summary:
        tag += f" [{summary.get('status', '?')}]"

    out = os.path.join(args.log_dir, "plots")
    os.makedirs(out, exist_ok=True)
    fig_desired(log, out, tag)
    fig_apf(log, out, tag)
    fig_errors(log, out, tag)
    fig_commands(log, out, tag, rotor_limit(scenario))
    fig_wrench(log, out, tag, summary)
    fig_path_3d(log, out, tag, obstacles, goals, start)
    fig_top_view(log, out, tag, obstacles, goals, start, args.log_dir)
    write_viewer(args.log_dir)
    return 0


def write_viewer(log_dir):
    """The interactive viewer (flight_viewer.py) next to the PNGs, when the run has a scene.json."""
    if not os.path.isfile(os.path.join(log_dir, "scene.json")):
        print("plot_flight: no scene.json (a run by an older uav_sim): no viewer", file=sys.stderr)
        return
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import flight_viewer
    try:
        print(flight_viewer.write_viewer(log_dir))
    except SystemExit:  # flight_viewer said why (e.g. three.js missing); the PNGs stand
        pass


if __name__ == "__main__":
    sys.exit(main())
