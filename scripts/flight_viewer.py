#!/usr/bin/env python3
"""The interactive 3D viewer of one uav_sim run: one self-contained HTML file (three.js inlined,
nothing fetched from the network) from LOG_DIR's log.csv, summary.json, scene.json and, for
online missions, map_history.csv and lidar_hits.csv. Prints the path it wrote.

    scripts/flight_viewer.py LOG_DIR [--out FILE] [--rate HZ]

The default output is LOG_DIR/plots/viewer.html, next to plot_flight.py's PNGs. The log is
decimated to --rate (default 25 Hz; the viewer interpolates the pose in between) and stored as
base64 float32 arrays. Frames: the data stay world NED; the page converts them for display
(x east, y up = altitude, z south; docs/getting_started.md). three.js comes from Debian's
libjs-three (/usr/share/javascript/three, or $GEOFLIGHT_THREE_JS_DIR). Needs numpy.
"""

import argparse
import base64
import csv
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(HERE, "flight_viewer.html")
THREE_DIRS = [d for d in (os.environ.get("GEOFLIGHT_THREE_JS_DIR"), "/usr/share/javascript/three") if d]


def fail(msg):
    print(f"flight_viewer: {msg}", file=sys.stderr)
    sys.exit(2)


def read_table(path):
    """A CSV with a header row -> dict column -> float array (empty dict when missing)."""
    if not os.path.isfile(path):
        return {}
    with open(path, newline="") as f:
        header = [h.strip() for h in next(csv.reader(f), [])]
    if not header:
        return {}
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        return {}
    return {name: data[:, i] for i, name in enumerate(header)}


def b64(a, dtype=np.float32):
    a = np.ascontiguousarray(a, dtype=dtype)
    return {"type": "i16" if dtype == np.int16 else "f32", "b64": base64.b64encode(a.astype("<" + a.dtype.str[1:]).tobytes()).decode()}


def decimate(t, rate_hz):
    """Row indices at most one per 1/rate_hz seconds, the first and the last always kept."""
    keep, next_t = [], -np.inf
    for i, ti in enumerate(t):
        if ti >= next_t - 1e-9:
            keep.append(i)
            next_t = ti + 1.0 / rate_hz
    if keep[-1] != len(t) - 1:
        keep.append(len(t) - 1)
    return np.array(keep)


def log_arrays(log, rows):
    def cols(fmt, axes="xyz"):
        return np.column_stack([log[fmt.format(a)][rows] for a in axes]).ravel()

    out = {"t": b64(log["t_s"][rows]), "p": b64(cols("p_{}_m")), "pd": b64(cols("pd_{}_m")),
           "v": b64(cols("v_{}_mps")), "q": b64(np.column_stack([log[c][rows] for c in ("q_w", "q_x", "q_y", "q_z")]).ravel())}
    if "F_att_x" in log:
        for k in ("F_att", "F_rep", "F_tot"):
            out[k] = b64(cols(k + "_{}"))
    if "clearance_m" in log:
        out["clearance"] = b64(log["clearance_m"][rows])
    return out


def map_intervals(history, resolution_m):
    """map_history.csv (t_s, centre, occupied 1/0, in time order) -> one interval [t_on, t_off)
    per stretch of time a voxel was occupied (t_off 1e9 while it still is), sorted by t_on."""
    if not history:
        return None
    idx = np.floor(np.column_stack([history["x_m"], history["y_m"], history["z_m"]]) / resolution_m).astype(np.int64)
    open_since, intervals = {}, []
    for k, t, occ in zip(map(tuple, idx), history["t_s"], history["occupied"]):
        if occ > 0.5:
            open_since.setdefault(k, t)
        elif k in open_since:
            intervals.append((open_since.pop(k), t, k))
    intervals += [(t, 1e9, k) for k, t in open_since.items()]
    intervals.sort(key=lambda iv: iv[0])
    keys = np.array([iv[2] for iv in intervals], dtype=np.int64).reshape(-1, 3)
    small = keys.size == 0 or np.abs(keys).max() < 32767
    centres = b64(keys, np.int16) if small else b64((keys + 0.5) * resolution_m)
    return {"resolution_m": resolution_m, "centres": centres,
            "t_on": b64([iv[0] for iv in intervals]), "t_off": b64([iv[1] for iv in intervals])}


def lidar_arrays(hits):
    if not hits:
        return None
    t = hits.get("t_s", np.zeros(len(hits["x_m"])))
    order = np.argsort(t, kind="stable")
    p = np.column_stack([hits["x_m"], hits["y_m"], hits["z_m"]])[order]
    return {"t": b64(t[order]), "p": b64(p.ravel())}


def three_sources():
    for d in THREE_DIRS:
        lib, orbit = os.path.join(d, "build", "three.min.js"), os.path.join(d, "examples", "js", "controls", "OrbitControls.js")
        if os.path.isfile(lib) and os.path.isfile(orbit):
            with open(lib) as f1, open(orbit) as f2:
                return f1.read(), f2.read()
    fail("three.js not found (apt install libjs-three, or set GEOFLIGHT_THREE_JS_DIR)")


def flight_data(log_dir, rate_hz):
    log = read_table(os.path.join(log_dir, "log.csv"))
    if not log:
        fail(f"{os.path.join(log_dir, 'log.csv')}: missing or no data rows")
    scene_path = os.path.join(log_dir, "scene.json")
    if not os.path.isfile(scene_path):
        fail(f"{scene_path}: not found (written by uav_sim --out since the viewer exists; fly the scenario again)")
    with open(scene_path) as f:
        scene = json.load(f)
    summary = {}
    if os.path.isfile(os.path.join(log_dir, "summary.json")):
        with open(os.path.join(log_dir, "summary.json")) as f:
            summary = json.load(f)
    rows = decimate(log["t_s"], rate_hz)
    title = f"{summary.get('scenario') or scene.get('scenario', '')} [{summary.get('status', '?')}]"
    sub = f"{scene.get('mission')}; {summary.get('status_detail', '')}"
    if summary.get("sim_time_s") is not None:
        sub += f"; {summary['sim_time_s']:.1f} s flown"
    data = {"title": title, "subtitle": sub, "scene": scene, "log": log_arrays(log, rows)}
    if scene.get("map_resolution_m"):
        data["map"] = map_intervals(read_table(os.path.join(log_dir, "map_history.csv")), scene["map_resolution_m"])
        data["lidar"] = lidar_arrays(read_table(os.path.join(log_dir, "lidar_hits.csv")))
    return data


def write_viewer(log_dir, out=None, rate_hz=25.0):
    """Writes the viewer of the run in log_dir; returns its path."""
    out = out or os.path.join(log_dir, "plots", "viewer.html")
    data = flight_data(log_dir, rate_hz)
    three, orbit = three_sources()
    with open(TEMPLATE) as f:
        html = f.read()
    # Markers inside <script> elements; a "</" in the data would end the element early.
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    for marker, text in (("/*THREE_JS*/", three), ("/*ORBIT_CONTROLS*/", orbit), ("/*FLIGHT_DATA*/", payload)):
        if marker not in html:
            fail(f"{TEMPLATE}: marker {marker} missing")
        html = html.replace(marker, text, 1)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".part"
    with open(tmp, "w") as f:
        f.write(html)
    os.replace(tmp, out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log_dir", help="directory written by uav_sim --out")
    ap.add_argument("--out", help="HTML file to write (default LOG_DIR/plots/viewer.html)")
    ap.add_argument("--rate", type=float, default=25.0, help="samples per second of the log kept (default 25)")
    args = ap.parse_args(argv)
    if not args.rate > 0:
        fail("--rate must be positive")
    print(write_viewer(args.log_dir, args.out, args.rate))
    return 0


if __name__ == "__main__":
    sys.exit(main())
