"""Flights through the Python package against uav_sim, and flights in threads.

Prints one line per measure:
  package_vs_uav_sim_<scenario> <ratio of the best real-time factors, package / uav_sim>
      (and the ratio of the medians, over alternating repetitions)
  threads_4_over_1 <median wall time of 4 flights in 4 threads / of 1 flight>
Run by ctest (label benchmark) with GEOFLIGHT_UAV_SIM set; `--quick` takes one repetition.

Each repetition of either side is a fresh process: on the reference machine (a 2-vCPU EPYC VM)
a process draws a speed at its start that holds for its life and differs by up to 1.4x between
processes (neither address-space randomisation, the hash seed nor the CPU sets it). With the
draws two-valued, a median of 5 or 15 processes lands on either value (ratios of medians of
0.85-1.44 were measured for the same two builds), while the best of them is each side's speed
in the fast draw: the best is the comparison, the median is printed beside it.
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import geoflight


def uav_sim_rtf(uav_sim, name, out):
    subprocess.run([uav_sim, "--quiet", "--scenario", name, "--out", out], check=False)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["real_time_factor"]


def package_rtf(name):
    code = f"import geoflight; print(geoflight.load_scenario({name!r}).run().summary['real_time_factor'])"
    r = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return float(r.stdout)


def main():
    uav_sim = os.environ["GEOFLIGHT_UAV_SIM"]
    # Alternating repetitions, each in its own process; free_flight takes ~15 ms, so it gets more.
    reps = 1 if "--quick" in sys.argv else 5
    out = tempfile.mkdtemp(prefix="geoflight_bench_")
    for name in ["free_flight.yaml", "city.yaml"]:
        package, cli = [], []
        for _ in range(reps * (3 if name == "free_flight.yaml" else 1)):
            package.append(package_rtf(name))
            cli.append(uav_sim_rtf(uav_sim, name, out))
        best = max(package) / max(cli)
        median = statistics.median(package) / statistics.median(cli)
        print(f"package_vs_uav_sim_{name.removesuffix('.yaml')} {best:.3f}  (best real-time factor "
              f"{max(package):.0f} against {max(cli):.0f}; medians {statistics.median(package):.0f} against "
              f"{statistics.median(cli):.0f}, ratio {median:.3f}; {len(cli)} processes each)")

    sc = geoflight.load_scenario("gazebo_offline.yaml")
    ones, fours = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        sc.run()
        ones.append(time.perf_counter() - t0)
        threads = [threading.Thread(target=sc.run) for _ in range(4)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        fours.append(time.perf_counter() - t0)
    one, four = statistics.median(ones), statistics.median(fours)
    print(f"threads_4_over_1 {four / one:.2f}  (1 flight {one:.3f} s, 4 flights in 4 threads {four:.3f} s, "
          f"{os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
