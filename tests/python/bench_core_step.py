"""Cost of one closed-loop step from Python: ctrl.update + alloc.allocate + sim.step (with the
state read back and set_achieved_thrust, as a custom loop does), on a waypoint loop around a
hover. Times N = 20000 steps, 5 times, and prints the median as `python_step_us <value>`.

    PYTHONPATH=<build>/python python tests/python/bench_core_step.py
"""

import statistics
import sys
import time

import numpy as np

import geoflight as gf

N = 20000
REPEATS = 5


def run_once(n):
    q = gf.ardrone()
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    alloc = gf.Allocator(q)
    sim = gf.QuadrotorSim(q, gf.SimParams())
    sim.reset(gf.RigidBodyState(p=np.array([0.0, 0.0, -5.0])))
    # A hover and a step to a waypoint 1 m away, switched every second.
    refs = [gf.FlatReference(p=np.array([0.0, 0.0, -5.0])), gf.FlatReference(p=np.array([1.0, 0.0, -5.0]))]
    t0 = time.perf_counter()
    for k in range(n):
        out = ctrl.update(sim.state(), refs[(k // 1000) & 1])
        cmd = alloc.allocate(out.wrench)
        ctrl.set_achieved_thrust(cmd.achieved.u_T_N)
        sim.step(cmd.speed_radps)
    elapsed = time.perf_counter() - t0
    if not np.all(np.isfinite(sim.state().p)):
        raise SystemExit("bench_core_step: the loop diverged")
    return elapsed / n * 1e6


def main():
    run_once(2000)  # warm-up
    times = [run_once(N) for _ in range(REPEATS)]
    print(f"python_step_us {statistics.median(times):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
