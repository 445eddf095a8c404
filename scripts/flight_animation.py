#!/usr/bin/env python3
"""An animation of one uav_sim run from a camera following the vehicle: the viewer's own
scene (scripts/flight_viewer.py), rendered frame by frame in headless Chromium, encoded to MP4
by ffmpeg (H.264), or to an animated GIF (Pillow) when ffmpeg is missing. Prints the path.

    scripts/flight_animation.py LOG_DIR [--speedup X] [--fps N] [--size WxH] [--out FILE]

Default LOG_DIR/plots/flight.mp4 (or flight.gif), 4x real time at 25 frames per second, 960x540.
The viewer (LOG_DIR/plots/viewer.html) is written first if it is missing. Frames are rendered
in batches, one Chromium process each: the page draws them itself (#record=..., JPEG data URLs
in its DOM) and --dump-dom hands them back, so no driver protocol is involved. Needs chromium
(Debian) with its software WebGL (SwiftShader).
"""

import argparse
import base64
import io
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import flight_viewer  # noqa: E402


def fail(msg, code=2):
    print(f"flight_animation: {msg}", file=sys.stderr)
    sys.exit(code)


def find_chromium():
    for name in (os.environ.get("GEOFLIGHT_CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def chromium_command(chromium, width, height):
    """Headless Chromium with software WebGL (SwiftShader through ANGLE: what works without a
    GPU in Debian's chromium 156), a fixed window and device scale."""
    cmd = [chromium, "--headless", "--disable-gpu-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
           "--force-device-scale-factor=1", f"--window-size={width},{height}", "--hide-scrollbars",
           "--mute-audio", "--no-first-run", "--disable-extensions", "--allow-file-access-from-files"]
    if os.geteuid() == 0:
        cmd.append("--no-sandbox")  # Chromium refuses to run as root with its sandbox
    return cmd


def dump_dom(chromium, url, width, height, timeout_s=600):
    with tempfile.TemporaryDirectory(prefix="geoflight-chromium-") as profile:
        cmd = chromium_command(chromium, width, height) + [f"--user-data-dir={profile}", "--dump-dom", url]
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout_s)
    if r.returncode != 0:
        fail(f"chromium failed ({r.returncode}): {r.stderr.decode(errors='replace')[-2000:]}")
    return r.stdout.decode()


def frames_of(dom):
    m = re.search(r'<pre id="frames">(data:[^<]*)</pre>', dom)
    lines = m.group(1).split("\n") if m else []
    return [base64.b64decode(line.split(",", 1)[1]) for line in lines if line.startswith("data:image/jpeg")]


def duration_of(log_dir):
    log = flight_viewer.read_table(os.path.join(log_dir, "log.csv"))
    return float(log["t_s"][0]), float(log["t_s"][-1])


def encode(frames, out, fps):
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg and not out.endswith(".gif"):
        cmd = [ffmpeg, "-y", "-loglevel", "error", "-f", "image2pipe", "-c:v", "mjpeg", "-framerate", str(fps), "-i", "-",
               "-c:v", "libx264", "-pix_fmt", "yuv420p", "-preset", "veryfast", "-crf", "23", "-movflags", "+faststart", out]
        p = subprocess.Popen(cmd, stdin=subprocess.PIPE)
        for f in frames:
            p.stdin.write(f)
        p.stdin.close()
        if p.wait() != 0:
            fail("ffmpeg failed")
        return out
    try:
        from PIL import Image
    except ImportError:
        fail("neither ffmpeg nor Pillow (python3-pil) is installed: no animation written")
    if not out.endswith(".gif"):
        out = os.path.splitext(out)[0] + ".gif"
    images = [Image.open(io.BytesIO(f)).convert("P", palette=Image.ADAPTIVE) for f in frames]
    images[0].save(out, save_all=True, append_images=images[1:], duration=round(1000 / fps), loop=0)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log_dir", help="directory written by uav_sim --out")
    ap.add_argument("--speedup", type=float, default=4.0, help="seconds of flight per second of video (default 4)")
    ap.add_argument("--fps", type=int, default=25, help="frames per second of video (default 25)")
    ap.add_argument("--size", default="960x540", help="frame size WxH in pixels (default 960x540)")
    ap.add_argument("--out", help="output file (default LOG_DIR/plots/flight.mp4, .gif without ffmpeg)")
    ap.add_argument("--batch", type=int, default=150, help="frames per Chromium process (default 150)")
    args = ap.parse_args(argv)
    if not (args.speedup > 0 and args.fps > 0 and args.batch > 0):
        fail("--speedup, --fps and --batch must be positive")
    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        fail(f"--size {args.size}: expected WxH, e.g. 960x540")
    chromium = find_chromium()
    if not chromium:
        fail("chromium not found (apt install chromium; scripts/setup.sh lists it): no animation written")
    viewer = os.path.join(args.log_dir, "plots", "viewer.html")
    if not os.path.isfile(viewer):
        flight_viewer.write_viewer(args.log_dir, viewer)
    t0, t1 = duration_of(args.log_dir)
    n = max(1, math.ceil((t1 - t0) * args.fps / args.speedup) + 1)
    url = "file://" + os.path.abspath(viewer)
    frames = []
    for first in range(0, n, args.batch):
        count = min(args.batch, n - first)
        dom = dump_dom(chromium, f"{url}#size={width}x{height}&camera=follow&scale=3&record={args.fps}:{args.speedup:g}:{first}:{count}",
                       width, height)
        got = frames_of(dom)
        if len(got) != count:
            fail(f"chromium returned {len(got)} of frames {first}..{first + count - 1} (WebGL unavailable?)")
        frames += got
    out = args.out or os.path.join(args.log_dir, "plots", "flight.mp4")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    print(encode(frames, out, args.fps))
    return 0


if __name__ == "__main__":
    sys.exit(main())
