"""Sweeps one controller gain over a scenario and plots the tracking error against it.

    python examples/python/gain_sweep.py                       # K_p of free_flight.yaml
    python examples/python/gain_sweep.py --scenario gazebo_offline.yaml --key controller.K_v \
        --values 2 3 4.7 6 8 --out sweep

Each value is set on all three axes through the scenario's own override keys (the keys of
uav_sim --set), the flights run in threads (the GIL is released while they fly), and the RMS
and maximum position errors of summary.json are written to OUT/sweep.csv and, with matplotlib,
plotted to OUT/sweep.png.
"""

import argparse
import csv
import os
from concurrent.futures import ThreadPoolExecutor

import geoflight


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default="free_flight.yaml")
    ap.add_argument("--key", default="controller.K_p", help="a 3-vector gain key of the scenario file")
    ap.add_argument("--values", type=float, nargs="+", default=[2, 3, 4, 6, 8, 12])
    ap.add_argument("--out", default="gain_sweep")
    args = ap.parse_args()

    def fly(value):
        s = geoflight.fly(args.scenario, {args.key: [value] * 3}).summary
        return value, s["rms_position_error_m"], s["max_position_error_m"], s["status"]

    with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        rows = list(pool.map(fly, args.values))

    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([args.key, "rms_position_error_m", "max_position_error_m", "status"])
        w.writerows(rows)
    for value, rms, peak, status in rows:
        print(f"{args.key} = {value:6.2f}: RMS error {rms:.4f} m, max {peak:.4f} m, {status}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"wrote {args.out}/sweep.csv (pip install matplotlib for the plot)")
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([r[0] for r in rows], [r[1] for r in rows], "o-", label="RMS")
    ax.plot([r[0] for r in rows], [r[2] for r in rows], "s--", label="max")
    ax.set_xlabel(f"{args.key} (all axes)")
    ax.set_ylabel("position error |p - p_d| (m)")
    ax.set_title(args.scenario)
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "sweep.png"), dpi=120)
    print(f"wrote {args.out}/sweep.csv and {args.out}/sweep.png")


if __name__ == "__main__":
    main()
