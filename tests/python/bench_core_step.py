"""Cost of one closed-loop step from Python: ctrl.update + alloc.allocate + sim.step, with the
state read back and the achieved thrust reported, as a custom loop does
(examples/python/custom_loop.py), on a hover and a 1 m waypoint step switched every second.
Times N = 20000 steps, 7 times, and prints the median wall time per step:

    python_step_us <value>        the loop as the example writes it (allocate(out), step(cmd))
    python_step_us_fields <value> the same through out.wrench, cmd.achieved.u_T_N and
                                  cmd.speed_radps: pybind11 properties and NumPy views

    PYTHONPATH=<build>/python python tests/python/bench_core_step.py

The machine's other load shows in the numbers: compare runs on a quiet machine.
"""

import statistics
import sys
import time

import numpy as np

import geoflight as gf

N = 20000
REPEATS = 7


def setup():
    q = gf.ardrone()
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    alloc = gf.Allocator(q)
    sim = gf.QuadrotorSim(q, gf.SimParams())
    sim.reset(gf.RigidBodyState(p=np.array([0.0, 0.0, -5.0])))
    refs = [gf.FlatReference(p=np.array([0.0, 0.0, -5.0])), gf.FlatReference(p=np.array([1.0, 0.0, -5.0]))]
    return ctrl, alloc, sim, refs


def loop(n):
    ctrl, alloc, sim, refs = setup()
    t0 = time.perf_counter()
    for k in range(n):
        out = ctrl.update(sim.state(), refs[(k // 1000) & 1])
        cmd = alloc.allocate(out)
        ctrl.set_achieved_thrust(cmd)
        sim.step(cmd)
    elapsed = time.perf_counter() - t0
    return elapsed / n * 1e6, sim.state()


def loop_fields(n):
    ctrl, alloc, sim, refs = setup()
    t0 = time.perf_counter()
    for k in range(n):
        out = ctrl.update(sim.state(), refs[(k // 1000) & 1])
        cmd = alloc.allocate(out.wrench)
        ctrl.set_achieved_thrust(cmd.achieved.u_T_N)
        sim.step(cmd.speed_radps)
    elapsed = time.perf_counter() - t0
    return elapsed / n * 1e6, sim.state()


def times_us(fn):
    fn(2000)  # warm-up
    times = []
    for _ in range(REPEATS):
        us, x = fn(N)
        if not (np.all(np.isfinite(x.p)) and abs(x.p[2] + 5.0) < 0.5):
            raise SystemExit("bench_core_step: the loop did not hold its altitude")
        times.append(us)
    return times


def main():
    # The median, and the fastest repetition: the machine's other load only adds time, so the
    # minimum is the loop's own cost when neighbours are busy.
    for name, fn in (("python_step_us", loop), ("python_step_us_fields", loop_fields)):
        t = times_us(fn)
        print(f"{name} {statistics.median(t):.3f}  (fastest of {REPEATS}: {min(t):.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
