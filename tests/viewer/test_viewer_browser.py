#!/usr/bin/env python3
"""The flight viewer in a real browser (ctest viewer_browser, label viewer).

    test_viewer_browser.py UAV_SIM SOURCE_DIR WORK_DIR

1. A short online flight (gazebo_online.yaml, 8 s): its viewer opened in headless Chromium at
   two slider positions (#t=...). At each: the page says it rendered; the screenshot is not
   blank; the vehicle is drawn where the log puts it (the log's position at t, projected with
   the camera the page reports, in the vehicle's colour); the obstacles of scene.json are drawn
   at their projected centres; and the map is larger at the later time (voxel instances drawn,
   and map-coloured pixels; as points, the software-WebGL default, and as cubes), as are the
   lidar returns shown.
2. Every shipped scenario (data/*.yaml, 3 s each) writes a viewer; free_flight (no obstacle),
   dynamic_apf and city (meshes, map) render in the browser.
Skipped (printing geoflight-viewer-skip) only when no Chromium is installed.
"""

import json
import math
import os
import re
import subprocess
import sys

import numpy as np
from PIL import Image

UAV_SIM, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, os.path.join(SOURCE, "scripts"))
import flight_animation  # noqa: E402
import flight_viewer  # noqa: E402

W, H = 1000, 700
BACKGROUND = np.array([0xee, 0xf1, 0xf5])
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def fly(scenario, out, duration_s):
    r = subprocess.run([UAV_SIM, "--scenario", scenario, "--out", out, "--quiet", "--set",
                        f"simulator.duration_s={duration_s}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"uav_sim {scenario}: exit {r.returncode}: {r.stderr}")


def render(chromium, viewer, fragment, png):
    """Screenshot and DOM of the viewer at a URL fragment; the state the page reports."""
    url = "file://" + os.path.abspath(viewer) + f"#size={W}x{H}&" + fragment
    cmd = flight_animation.chromium_command(chromium, W, H) + [
        f"--user-data-dir={os.path.join(WORK, 'profile')}", f"--screenshot={png}", "--dump-dom", url]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    m = re.search(r'<pre id="status">(.*?)</pre>', r.stdout, re.S)
    if r.returncode != 0 or not m or not m.group(1).strip():
        sys.exit(f"the viewer did not report a render ({r.returncode}): {r.stderr[-1500:]}")
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&")), np.asarray(Image.open(png).convert("RGB"))


def project(state, p_ned):
    """The log's NED point through the page's camera (its projection x view matrix, column
    major), with this test's own NED -> display map (x3, y3, z3) = (y, -z, -x)."""
    M = np.array(state["camera"]).reshape(4, 4).T
    c = M @ np.array([p_ned[1], -p_ned[2], -p_ned[0], 1.0])
    x, y = c[0] / c[3], c[1] / c[3]
    return (x + 1) / 2 * state["width"], (1 - y) / 2 * state["height"]


def window(img, x, y, r):
    xi, yi = int(round(x)), int(round(y))
    return img[max(0, yi - r):yi + r + 1, max(0, xi - r):xi + r + 1].reshape(-1, 3).astype(int)


def is_vehicle(px):  # the body's red (0xe3122d, shaded)
    return (px[:, 0] > 120) & (px[:, 1] < 90) & (px[:, 2] < 110)


def is_obstacle(px):  # the obstacles' blue-grey (0x9da8b5, shaded): neither background nor coloured
    spread = px.max(axis=1) - px.min(axis=1)
    return (spread < 60) & (px.mean(axis=1) < 215) & (px.mean(axis=1) > 60) & (px[:, 2] >= px[:, 0])


def map_pixels(img):  # the voxels' purple (0x8e3cc8, shaded)
    px = img.reshape(-1, 3).astype(int)
    return int(np.count_nonzero((px[:, 0] > px[:, 1] + 35) & (px[:, 2] > px[:, 1] + 60)))


def log_position(log_dir, t):
    log = flight_viewer.read_table(os.path.join(log_dir, "log.csv"))
    i = int(np.searchsorted(log["t_s"], t, side="right")) - 1
    return np.array([log["p_x_m"][i], log["p_y_m"][i], log["p_z_m"][i]])


def online_flight(chromium):
    out = os.path.join(WORK, "gazebo_online")
    fly("gazebo_online.yaml", out, 8)
    viewer = flight_viewer.write_viewer(out)
    with open(os.path.join(out, "scene.json")) as f:
        scene = json.load(f)
    results = {}
    for t in (2.0, 7.5):
        png = os.path.join(WORK, f"gazebo_online_t{t:g}.png")
        state, img = render(chromium, viewer, f"t={t}", png)
        print(f"t = {t}: {png}: {json.dumps({k: state[k] for k in ('t', 'voxels', 'lidar', 'vehicle')})}")
        check(abs(state["t"] - t) < 1e-6, f"t={t}: the slider is at {t}")
        px = img.reshape(-1, 3).astype(int)
        not_bg = np.count_nonzero(np.abs(px - BACKGROUND).sum(axis=1) > 30)
        check(not_bg > 0.05 * len(px), f"t={t}: not blank ({not_bg} of {len(px)} pixels are not background)")
        # The vehicle where the log puts it, in its colour.
        x, y = project(state, log_position(out, t))
        check(math.hypot(x - state["vehicle"]["x"], y - state["vehicle"]["y"]) < 3.0,
              f"t={t}: the page's vehicle at ({state['vehicle']['x']:.0f}, {state['vehicle']['y']:.0f}) px, "
              f"the log's position projects to ({x:.0f}, {y:.0f})")
        red = int(np.count_nonzero(is_vehicle(window(img, x, y, 6))))
        check(red >= 4, f"t={t}: vehicle-coloured pixels around the log's position: {red}")
        # The obstacles of scene.json at their projected centres.
        drawn = 0
        for o in scene["obstacles"]:
            c = np.array(o["vertices_m"]).reshape(-1, 3).mean(axis=0)
            ox, oy = project(state, c)
            ok = 0 <= ox < W and 0 <= oy < H and np.count_nonzero(is_obstacle(window(img, ox, oy, 2))) >= 13
            print(f"     obstacle {o['name']} at ({ox:.0f}, {oy:.0f}) px: {'drawn' if ok else 'not seen'}")
            drawn += ok
        check(drawn == len(scene["obstacles"]), f"t={t}: obstacles drawn at their places: {drawn} of {len(scene['obstacles'])}")
        results[t] = (state, map_pixels(img))
    (s0, m0), (s1, m1) = results[2.0], results[7.5]
    check(s1["voxels"] > s0["voxels"] > 0, f"map voxels drawn grow: {s0['voxels']} -> {s1['voxels']} ({s1['voxel_style']})")
    check(m1 > m0, f"map-coloured pixels grow: {m0} -> {m1}")
    # The cubes a GPU draws (headless Chromium's software WebGL draws points by default).
    cubes, img = render(chromium, viewer, "t=7.5&voxels=cubes", os.path.join(WORK, "gazebo_online_cubes.png"))
    check(cubes["voxel_style"] == "cubes" and cubes["voxels"] == s1["voxels"] and map_pixels(img) > 0.5 * m1,
          f"as cubes: {cubes['voxels']} voxels, {map_pixels(img)} map-coloured pixels")
    check(s1["lidar"] > s0["lidar"] > 0, f"lidar returns shown grow: {s0['lidar']} -> {s1['lidar']}")


def every_scenario(chromium):
    data = os.path.join(SOURCE, "data")
    for f in sorted(os.listdir(data)):
        if not f.endswith(".yaml"):
            continue
        out = os.path.join(WORK, "all", f[:-5])
        fly(f, out, 3)
        viewer = flight_viewer.write_viewer(out)
        size = os.path.getsize(viewer)
        check(size > 100_000, f"{f}: viewer written ({size / 1e6:.2f} MB)")
        if f in ("free_flight.yaml", "dynamic_apf.yaml", "city.yaml"):
            png = os.path.join(WORK, f"{f[:-5]}.png")
            state, img = render(chromium, viewer, "t=2", png)
            px = img.reshape(-1, 3).astype(int)
            not_bg = np.count_nonzero(np.abs(px - BACKGROUND).sum(axis=1) > 30)
            x, y = project(state, log_position(out, 2.0))
            red = int(np.count_nonzero(is_vehicle(window(img, x, y, 6))))
            check(not_bg > 0.02 * len(px) and red >= 4,
                  f"{f}: renders ({not_bg} pixels drawn, {red} vehicle pixels at the log's position)")


def main():
    chromium = flight_animation.find_chromium()
    if not chromium:
        print("geoflight-viewer-skip: no chromium installed (apt install chromium; scripts/setup.sh lists it)")
        return 0
    os.makedirs(WORK, exist_ok=True)
    online_flight(chromium)
    every_scenario(chromium)
    if failures:
        print(f"{len(failures)} check(s) failed", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
