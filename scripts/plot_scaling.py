#!/usr/bin/env python3
"""Plot how geoflight's costs grow with the world, from bench_scaling's JSON output.

    python3 scripts/plot_scaling.py build/tests/benchmarks/bench_scaling.json docs/img/scaling.png

One panel per family of BM_Scaling* benchmarks (median of the repetitions when present):
time per call against the world's size (obstacles or occupied voxels), log-log, with the
ratio largest / smallest in the legend. A flat line is a cost that does not grow.
"""
import json
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FAMILIES = {
    "BM_ScalingOfflineApfForce": ("offline APF force", "cylinders in the world"),
    "BM_ScalingCollisionCheck": ("collision check (min_distance)", "cylinders in the world"),
    "BM_ScalingOnlineApfQuery": ("online APF query (walk every query)", "occupied voxels in the map"),
    "BM_ScalingMapUpdate": ("map update, one 720-beam scan", "occupied voxels in the map"),
}
TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}


def medians(path):
    with open(path) as f:
        data = json.load(f)
    runs = defaultdict(dict)  # family -> size -> time (us)
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        family, _, arg = name.partition("/")
        if family not in FAMILIES or not arg.isdigit():
            continue
        aggregate = b.get("aggregate_name")
        if aggregate not in (None, "median"):
            continue
        size = int(arg)
        # An aggregate median wins over a single run of the same benchmark.
        if aggregate == "median" or size not in runs[family]:
            runs[family][size] = b["real_time"] * TO_US[b["time_unit"]]
    return runs, data.get("context", {})


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    runs, context = medians(argv[1])
    missing = [f for f in FAMILIES if len(runs.get(f, {})) < 2]
    if missing:
        print(f"{argv[1]}: no BM_Scaling results for {', '.join(missing)} (expected bench_scaling's JSON)",
              file=sys.stderr)
        return 2
    fig, axes = plt.subplots(1, len(FAMILIES), figsize=(4.2 * len(FAMILIES), 3.6))
    for ax, (family, (title, xlabel)) in zip(axes, FAMILIES.items()):
        sizes = sorted(runs[family])
        times = [runs[family][s] for s in sizes]
        ax.loglog(sizes, times, "o-", label=f"largest / smallest {times[-1] / times[0]:.2f}")
        ax.set_ylim(min(times) / 3, max(times) * 3)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("time a call (us)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"geoflight: cost against world size ({context.get('date', '')}, "
                 f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz)", fontsize=10)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    print(f"wrote {argv[2]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
