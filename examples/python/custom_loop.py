"""A closed loop written in Python: geometric controller + allocator + RK4 plant flying the
paper's free_flight mission (from rest on the ground to [10, 10, -10] m NED along a
minimum-jerk reference) at 1 kHz, one call per block per step.

    python examples/python/custom_loop.py   (with geoflight installed, or PYTHONPATH=<build>/python)

Every block is the compiled C++ one; the loop only passes their results on. It is the loop
geoflight.run flies for this scenario, in a few lines, to start your own from: add an
estimator, a disturbance or your own reference between the calls.
"""

import numpy as np

import geoflight as gf


def main():
    sc = gf.load_scenario("free_flight.yaml")  # a bare name resolves in the data directory
    wps = sc.mission.waypoints
    # The reference: a minimum-jerk spline through the timed waypoints (world NED, m; yaw, rad).
    traj = gf.MinJerkTrajectory([w.t_s for w in wps], [w.position_m for w in wps], [w.yaw_rad for w in wps])

    ctrl = gf.GeometricController(sc.vehicle, sc.controller)  # what the controller believes
    alloc = gf.Allocator(sc.vehicle)  # onboard too: wrench -> rotor speeds, within the rotor limits
    sim = gf.QuadrotorSim(sc.plant, sc.simulator)  # the vehicle that flies
    sim.reset(sc.start)

    dt = sc.simulator.dt_s  # 1 ms: controller and plant at 1 kHz
    for k in range(int(round(sc.duration_s / dt))):
        out = ctrl.update(sim.state(), traj.evaluate(k * dt))  # eqs. (8)-(13): u_T, tau
        cmd = alloc.allocate(out)  # inverse of eq. (4) on out.wrench: rotor speeds within their limits
        ctrl.set_achieved_thrust(cmd)  # the thrust the rotors really give: cmd.achieved.u_T_N
        sim.step(cmd)  # one RK4 step with the rotor speed commands cmd.speed_radps

    goal = np.asarray(wps[-1].position_m)
    err = np.linalg.norm(sim.state().p - goal)
    print(f"t = {sim.time_s():.3f} s, position {np.round(sim.state().p, 4)} m, goal {goal} m")
    print(f"final error {err:.3e} m ({100 * err:.4f} cm)")


if __name__ == "__main__":
    main()
