"""The core's per-step classes from Python: every bound type round-trips, bad parameters raise
ValueError naming the field, and the classes keep their physical properties when driven from a
Python loop (allocation, hover, trajectory, APF law, estimator, a whole free_flight)."""

import copy
import math
import weakref

import numpy as np
import pytest

import geoflight as gf

G = 9.81


def hover_state(p=(0.0, 0.0, -5.0)):
    return gf.RigidBodyState(p=np.array(p))


# ---- round trips --------------------------------------------------------------------------


def test_allocation_result_round_trip():
    r = gf.AllocationResult()
    r.speed_radps = [1.0, 2.0, 3.0, 4.0]
    r.achieved = gf.Wrench(10.0, [0.1, 0.2, 0.3])
    r.unallocated = gf.Wrench(1.0, np.array([0.0, -0.1, 0.0]))
    r.saturated_rotors = 5
    r.thrust_limited = True
    r.roll_pitch_limited = False
    r.yaw_limited = True
    r.demand_nonfinite = True
    np.testing.assert_array_equal(r.speed_radps, [1, 2, 3, 4])
    assert r.achieved.u_T_N == 10.0
    np.testing.assert_array_equal(r.achieved.tau_Nm, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(r.unallocated.tau_Nm, [0.0, -0.1, 0.0])
    assert r.saturated_rotors == 5
    assert (r.thrust_limited, r.roll_pitch_limited, r.yaw_limited, r.demand_nonfinite) == (True, False, True, True)
    assert r.saturated()
    r.thrust_limited = r.yaw_limited = False
    assert not r.saturated()
    c = copy.deepcopy(r)
    c.speed_radps[0] = 9.0
    assert r.speed_radps[0] == 1.0


def test_controller_output_round_trip():
    o = gf.ControllerOutput()
    values = {
        "e_p": [1.0, 2.0, 3.0],
        "e_v": np.array([0.1, 0.2, 0.3]),
        "e_R": [0.01, 0.02, 0.03],
        "e_omega": [-1.0, 0.0, 1.0],
        "F_d": [0.0, 0.0, 14.9],
        "omega_d": [0.5, 0.6, 0.7],
        "omega_dot_d": [5.0, 6.0, 7.0],
    }
    for k, v in values.items():
        setattr(o, k, v)
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    o.R_d = R
    o.wrench = gf.Wrench(12.0, [0.0, 0.1, 0.0])
    o.status = gf.kStatusTiltLimited | gf.kStatusThrustClamped
    for k, v in values.items():
        np.testing.assert_array_equal(getattr(o, k), v)
    np.testing.assert_array_equal(o.R_d, R)
    assert o.wrench.u_T_N == 12.0
    assert o.status == gf.kStatusTiltLimited | gf.kStatusThrustClamped


def test_status_bits():
    bits = [gf.kStatusNonfiniteState, gf.kStatusNonfiniteReference, gf.kStatusHeadingSingular,
            gf.kStatusThrustClamped, gf.kStatusTiltLimited, gf.kStatusPositionErrorSaturated,
            gf.kStatusVelocityErrorSaturated]
    assert gf.kStatusOk == 0
    assert bits == [1 << i for i in range(7)]


def test_wrench_estimator_params_and_input_round_trip():
    p = gf.WrenchEstimatorParams()
    p.mass_kg = 1.52
    J = np.diag([0.0347563, 0.0458929, 0.0977])
    p.inertia_kgm2 = J
    p.gravity_mps2 = 9.8
    p.order = 3
    p.cutoff_radps = 0.0
    p.gains = [10.0, 20.0, 30.0]
    p.nominal_dt_s = 1e-3
    assert (p.mass_kg, p.gravity_mps2, p.order, p.cutoff_radps, p.nominal_dt_s) == (1.52, 9.8, 3, 0.0, 1e-3)
    np.testing.assert_array_equal(p.inertia_kgm2, J)
    assert p.gains == [10.0, 20.0, 30.0, 0, 0, 0, 0, 0]
    assert p.check() is None
    p.validate()

    x = gf.WrenchEstimatorInput()
    x.velocity_world_mps = [1.0, 2.0, 3.0]
    x.omega_body_radps = np.array([0.1, 0.2, 0.3])
    x.R_body_to_world = np.eye(3)
    x.thrust_N = 14.0
    x.torque_body_Nm = [0.01, 0.02, 0.03]
    np.testing.assert_array_equal(x.velocity_world_mps, [1, 2, 3])
    np.testing.assert_array_equal(x.omega_body_radps, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(x.R_body_to_world, np.eye(3))
    assert x.thrust_N == 14.0
    np.testing.assert_array_equal(x.torque_body_Nm, [0.01, 0.02, 0.03])
    s = gf.RigidBodyState(v=[1.0, 2.0, 3.0], omega=[0.1, 0.2, 0.3])
    z = gf.WrenchEstimatorInput.from_state(s, gf.Wrench(14.0, [0.01, 0.02, 0.03]))
    for f in ("velocity_world_mps", "omega_body_radps", "R_body_to_world", "thrust_N", "torque_body_Nm"):
        np.testing.assert_array_equal(getattr(z, f), getattr(x, f))
    y = gf.WrenchEstimatorInput(velocity_world_mps=[1, 2, 3], thrust_N=14.0)
    np.testing.assert_array_equal(y.velocity_world_mps, [1, 2, 3])
    assert y.thrust_N == 14.0


def test_mass_estimator_params_round_trip():
    p = gf.MassEstimatorParams()
    p.nominal_mass_kg = 1.5
    p.gravity_mps2 = 9.8
    p.window_s = 0.5
    p.tolerance_kg = 2e-3
    assert (p.nominal_mass_kg, p.gravity_mps2, p.window_s, p.tolerance_kg) == (1.5, 9.8, 0.5, 2e-3)
    assert p.check() is None


def test_apf_params_round_trip():
    a = gf.AttractiveParams()
    a.k_a, a.switch_distance_m = 1.5, 2.0
    assert (a.k_a, a.switch_distance_m) == (1.5, 2.0)
    r = gf.RepulsiveParams()
    r.k_r, r.eta0_m, r.gamma = 0.5, 3.0, 2
    assert (r.k_r, r.eta0_m, r.gamma) == (0.5, 3.0, 2)
    ap = gf.ApfParams()
    ap.attractive = a
    ap.repulsive = r
    ap.eta_min_m = 0.1
    assert ap.attractive.k_a == 1.5 and ap.repulsive.gamma == 2 and ap.eta_min_m == 0.1
    o = gf.ObstacleInfluence()
    o.eta_m = 1.0
    o.nearest_m = [1.0, 2.0, 3.0]
    o.inside = True
    o.params = r
    assert o.eta_m == 1.0 and o.inside and o.params.k_r == 0.5
    np.testing.assert_array_equal(o.nearest_m, [1, 2, 3])
    f = gf.ApfForce()
    f.attractive, f.repulsive, f.total = [1, 0, 0], [0, 1, 0], [1, 1, 0]
    f.min_eta_m, f.inside, f.obstacles_in_range = 0.5, True, 3
    np.testing.assert_array_equal(f.total, [1, 1, 0])
    assert (f.min_eta_m, f.inside, f.obstacles_in_range) == (0.5, True, 3)


def test_accessors_return_copies():
    q = gf.ardrone()
    sim = gf.QuadrotorSim(q, gf.SimParams())
    sim.reset(hover_state())
    x = sim.state()
    x.p[0] = 100.0
    assert sim.state().p[0] == 0.0
    alloc = gf.Allocator(q)
    speeds = alloc.allocate(gf.Wrench(q.mass_kg * G)).speed_radps
    x_before = sim.state()
    sim.step(speeds)
    assert x_before.p[2] == -5.0 and x_before.rotor_speed_radps[0] == 0.0
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    out = ctrl.update(sim.state(), gf.FlatReference(p=[1.0, 0.0, -5.0]))
    e_p = out.e_p.copy()
    ctrl.update(sim.state(), gf.FlatReference(p=[0.0, 2.0, -5.0]))
    np.testing.assert_array_equal(out.e_p, e_p)
    ctrl.output().wrench.u_T_N = -1.0
    assert ctrl.output().wrench.u_T_N > 0.0


def test_recycled_results_never_change_what_someone_still_holds():
    # state(), update() and allocate() refill a previous result that nothing refers to any more;
    # a result held by a name, a list, a NumPy view of one of its fields or a weak reference
    # must keep its values, and each call must return the current values.
    q = gf.ardrone()
    sim = gf.QuadrotorSim(q, gf.SimParams())
    sim.reset(hover_state())
    alloc = gf.Allocator(q)
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    ref = gf.FlatReference(p=[1.0, -1.0, -6.0], yaw=0.3)
    kept, views, weak, expected = [], [], [], []
    for k in range(60):
        x = sim.state()
        out = ctrl.update(x, ref)
        cmd = alloc.allocate(out)
        assert x.p.tolist() == sim.state().p.tolist()
        assert out.e_p.tolist() == (x.p - ref.p).tolist()
        assert cmd.speed_radps.tolist() == alloc.allocate(out.wrench).speed_radps.tolist()
        if k % 10 == 0:
            kept.append((sim.state(), ctrl.update(x, ref), alloc.allocate(out)))
            expected.append((x.p.copy(), out.e_p.copy(), cmd.speed_radps.copy()))
            views.append(sim.state().p)  # the view alone keeps its state alive
            w = weakref.ref(alloc.allocate(out))  # dead at once: nothing holds it
            weak.append(w)
        ctrl.set_achieved_thrust(cmd)
        sim.step(cmd)
    for (x, out, cmd), (p, e_p, w), v in zip(kept, expected, views):
        assert x.p.tolist() == p.tolist() and v.tolist() == p.tolist()
        assert out.e_p.tolist() == e_p.tolist() and cmd.speed_radps.tolist() == w.tolist()
    assert all(w() is None for w in weak)
    # an object with a live weak reference is not refilled either
    x = sim.state()
    w = weakref.ref(x)
    p = x.p.copy()
    del x
    sim.step(alloc.allocate(ctrl.update(sim.state(), ref)))
    if w() is not None:
        assert w().p.tolist() == p.tolist()


def test_per_step_methods_take_keywords_subclasses_and_name_bad_arguments():
    q = gf.ardrone()
    sim = gf.QuadrotorSim(q, gf.SimParams())
    sim.reset(hover_state())
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    alloc = gf.Allocator(q)
    ref = gf.FlatReference(p=[0.5, 0.0, -5.0])

    class MyState(gf.RigidBodyState):
        pass

    x = MyState(p=[0.0, 0.0, -5.0])
    a = ctrl.update(x, ref).wrench
    b = ctrl.update(ref=ref, x=sim.state()).wrench
    assert (a.u_T_N, a.tau_Nm.tolist()) == (b.u_T_N, b.tau_Nm.tolist())
    cmd = alloc.allocate(demand=b)
    twin = copy.deepcopy(sim)
    sim.step(cmd, ext=gf.ExternalWrench())
    twin.step(speed_cmd_radps=cmd.speed_radps)
    assert sim.state().v.tolist() == twin.state().v.tolist()
    ctrl.set_achieved_thrust(u_T_N=cmd)
    assert ctrl.achieved_thrust_N() == cmd.achieved.u_T_N
    with pytest.raises(TypeError, match=r"update\(\): ref: expected a FlatReference, got str"):
        ctrl.update(x, "here")
    with pytest.raises(TypeError, match=r"allocate\(\): demand: expected a Wrench or a ControllerOutput"):
        alloc.allocate(3.0)
    with pytest.raises(TypeError, match=r"step\(\): ext: expected an ExternalWrench"):
        sim.step(cmd, ext=1)
    with pytest.raises(TypeError, match=r"update\(\) missing required argument 'ref'"):
        ctrl.update(x)
    with pytest.raises(TypeError, match=r"step\(\) got an unexpected keyword argument 'speed'"):
        sim.step(speed=cmd)
    with pytest.raises(TypeError, match=r"step\(\) got multiple values for argument 'speed_cmd_radps'"):
        sim.step(cmd, speed_cmd_radps=cmd)
    with pytest.raises(TypeError, match=r"state\(\) takes 0 positional arguments but 1 were given"):
        sim.state(1)
    with pytest.raises(TypeError):
        gf.QuadrotorSim.state(ctrl)  # not a QuadrotorSim
    assert gf.GeometricController.update.__doc__.startswith("update(self: geoflight._geoflight.GeometricController")


def test_eigen_fields_are_writable_views_of_their_object():
    o = gf.ControllerOutput()
    o.e_p[1] = 2.5
    o.R_d[0, 1] = 0.5
    assert o.e_p[1] == 2.5 and o.R_d[0, 1] == 0.5
    r = gf.AllocationResult()
    r.speed_radps[3] = 7.0
    assert list(r.speed_radps) == [0, 0, 0, 7.0]
    x = gf.WrenchEstimatorInput()
    x.torque_body_Nm[2] = -1.0
    assert x.torque_body_Nm[2] == -1.0
    f = gf.ApfForce()
    f.total[0] = 3.0
    assert f.total[0] == 3.0
    with pytest.raises(TypeError):
        o.e_p = [1.0, 2.0]  # wrong shape
    # the state types too: a reference or a state edited in place
    ref = gf.FlatReference()
    ref.p[2] = -5.0
    assert ref.p[2] == -5.0
    x = gf.RigidBodyState()
    x.R[0, 0] = -1.0
    x.rotor_speed_radps[1] = 300.0
    assert x.R[0, 0] == -1.0 and x.rotor_speed_radps[1] == 300.0
    c = gf.ControllerParams()
    c.gains.K_p[0] = 7.0
    assert c.gains.K_p[0] == 7.0


def test_stateful_objects_copy_and_run_on_identically():
    q = gf.ardrone()
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    sim = gf.QuadrotorSim(q, gf.SimParams())
    alloc = gf.Allocator(q)
    sim.reset(hover_state())
    ref = gf.FlatReference(p=[1.0, -1.0, -6.0], yaw=0.3)
    for _ in range(50):
        sim.step(alloc.allocate(ctrl.update(sim.state(), ref).wrench))
    ctrl2, sim2, alloc2 = copy.copy(ctrl), copy.deepcopy(sim), copy.copy(alloc)
    for c, s_, a in ((ctrl, sim, alloc), (ctrl2, sim2, alloc2)):
        for _ in range(50):
            s_.step(a.allocate(c.update(s_.state(), ref).wrench))
    np.testing.assert_array_equal(sim.state().p, sim2.state().p)
    np.testing.assert_array_equal(ctrl.output().e_R, ctrl2.output().e_R)
    assert sim.time_s() == sim2.time_s() == pytest.approx(0.1)

    traj = gf.MinJerkTrajectory([0.0, 1.0, 3.0], [[0, 0, 0], [1, 0, 0], [1, 1, -1]])
    assert copy.deepcopy(traj).evaluate(2.0).p.tolist() == traj.evaluate(2.0).p.tolist()
    src = gf.SurfacePointSource([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    assert [p.tolist() for p in copy.copy(src).points()] == [[1, 2, 3], [4, 5, 6]]
    assert [s.name for s in (gf.EstimatorStatus.kNotStarted, gf.EstimatorStatus.kOk,
                             gf.EstimatorStatus.kInputRejected, gf.EstimatorStatus.kResultRejected)] == \
        ["kNotStarted", "kOk", "kInputRejected", "kResultRejected"]


# ---- bad parameters -----------------------------------------------------------------------


def raises_naming(field, fn, *args):
    with pytest.raises(ValueError, match=field.replace(".", r"\.").replace("[", r"\[").replace("]", r"\]")):
        fn(*args)


def test_value_errors_name_the_field():
    q = gf.ardrone()
    q.mass_kg = -1.0
    raises_naming("mass_kg", gf.Allocator, q)
    raises_naming("mass_kg", gf.QuadrotorSim, q, gf.SimParams())
    assert "mass_kg" in gf.Allocator.check(q)
    assert gf.Allocator.check(gf.ardrone()) is None

    c = gf.ControllerParams()
    c.gains.K_p = [-1.0, 1.0, 1.0]
    raises_naming("gains.K_p", gf.GeometricController, gf.ardrone(), c)
    c = gf.ControllerParams()
    c.max_tilt_rad = 2.0
    raises_naming("max_tilt_rad", gf.GeometricController, gf.ardrone(), c)

    s = gf.SimParams()
    s.dt_s = 0.0
    raises_naming("dt_s", gf.QuadrotorSim, gf.ardrone(), s)

    w = gf.WrenchEstimatorParams()
    raises_naming("mass_kg", gf.WrenchEstimator, w)
    w.mass_kg = 1.0
    w.inertia_kgm2 = np.eye(3)
    w.cutoff_radps = 10.0
    w.order = 9
    raises_naming("order", gf.WrenchEstimator, w)
    w.order = 2
    w.gains = [1.0]
    raises_naming("gains", gf.WrenchEstimator, w)
    with pytest.raises(ValueError, match="gains"):
        w.gains = [1.0] * 9

    m = gf.MassEstimatorParams()
    m.nominal_mass_kg = 1.0
    m.window_s = 0.0
    raises_naming("window_s", gf.MassEstimator, m)

    raises_naming("cutoff_radps", gf.butterworth_gains, 3, -1.0)
    raises_naming("order", gf.butterworth_coefficients, 0, 10.0)

    raises_naming("times_s", gf.MinJerkTrajectory, [0.0, 0.0], [[0, 0, 0], [1, 1, 1]])
    raises_naming("positions_m", gf.MinJerkTrajectory, [0.0, 1.0], [[0, 0, 0]])
    raises_naming("positions_m", gf.MinJerkTrajectory, [0.0, 1.0], np.zeros((2, 2)))
    raises_naming("yaw_rad", gf.MinJerkTrajectory, [0.0, 1.0], np.zeros((2, 3)), [0.0])

    raises_naming("k_a", gf.attractive_force, [0, 0, 0], [1, 0, 0], gf.AttractiveParams(-1.0))
    raises_naming("gamma", gf.repulsive_magnitude, 1.0, gf.RepulsiveParams(0.8, 2.5, 4))
    raises_naming("eta0_m", gf.repulsive_force, [0, 0, 0],
                  gf.ObstacleInfluence(1.0, [1, 0, 0], False, gf.RepulsiveParams(0.8, -1.0, 3)))
    ap = gf.ApfParams()
    ap.eta_min_m = 10.0
    raises_naming("eta_min_m", gf.total_force, [0, 0, 0], [1, 0, 0], ap)
    raises_naming("n_heights", gf.discretise_cylinder_surface, 0, 0, 1, 2, 8, 1)
    raises_naming("vehicle_radius_m", gf.SurfacePointSource, [[0, 0, 0]], gf.RepulsiveParams(), -1.0)


# ---- allocation ---------------------------------------------------------------------------


def test_allocate_then_forward_gives_back_a_feasible_demand():
    q = gf.ardrone()
    alloc = gf.Allocator(q)
    assert 0.0 <= alloc.thrust_min_N() < q.mass_kg * G < alloc.thrust_max_N()
    np.testing.assert_allclose(alloc.matrix(), q.allocation_matrix(), rtol=0, atol=0)
    for demand in [gf.Wrench(q.mass_kg * G, [0.01, -0.02, 0.005]), gf.Wrench(10.0, [-0.05, 0.03, -0.01]),
                   gf.Wrench(20.0)]:
        r = alloc.allocate(demand)
        assert not r.saturated() and r.saturated_rotors == 0
        back = alloc.wrench_from_speeds(r.speed_radps)
        assert abs(back.u_T_N - demand.u_T_N) < 1e-9
        np.testing.assert_allclose(back.tau_Nm, demand.tau_Nm, rtol=0, atol=1e-9)
        assert r.achieved.u_T_N == demand.u_T_N
        assert r.unallocated.u_T_N == 0.0


def test_infeasible_demand_is_reported():
    alloc = gf.Allocator(gf.ardrone())
    r = alloc.allocate(gf.Wrench(10 * alloc.thrust_max_N()))
    assert r.thrust_limited and r.saturated() and r.saturated_rotors == 0b1111
    assert r.unallocated.u_T_N > 0.0
    r = alloc.allocate(gf.Wrench(float("nan")))
    assert r.demand_nonfinite


def test_hover_allocates_four_equal_speeds():
    q = gf.ardrone()
    r = gf.Allocator(q).allocate(gf.Wrench(q.mass_kg * q.gravity_mps2))
    s = r.speed_radps
    assert s[0] > 0.0
    np.testing.assert_allclose(s, np.full(4, s[0]), rtol=1e-12, atol=0)
    # and the thrust of each rotor is a quarter of the weight
    assert math.isclose(q.rotors[0].c_T * s[0] ** 2, q.mass_kg * q.gravity_mps2 / 4, rel_tol=1e-12)


# ---- plant --------------------------------------------------------------------------------


def test_plant_with_hover_speeds_stays_put():
    q = gf.ardrone()
    speeds = gf.Allocator(q).allocate(gf.Wrench(q.mass_kg * q.gravity_mps2)).speed_radps
    sim = gf.QuadrotorSim(q, gf.SimParams())
    x0 = gf.RigidBodyState(p=[1.0, 2.0, -5.0], rotor_speed_radps=speeds)
    sim.reset(x0, 3.0)
    for _ in range(2000):
        sim.step(speeds)
    x = sim.state()
    assert math.isclose(sim.time_s(), 5.0, rel_tol=1e-12)
    np.testing.assert_allclose(x.p, [1.0, 2.0, -5.0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(x.v, 0.0, atol=1e-9)
    np.testing.assert_allclose(x.omega, 0.0, atol=1e-9)
    np.testing.assert_allclose(x.R, np.eye(3), atol=1e-12)
    assert not sim.in_ground_contact()
    # the command from a list, an array or the AllocationResult itself: the same step
    a, b = gf.QuadrotorSim(q, gf.SimParams()), gf.QuadrotorSim(q, gf.SimParams())
    cmd = gf.Allocator(q).allocate(gf.Wrench(16.0, [0.01, 0.0, 0.0]))
    a.reset(x0)
    b.reset(x0)
    a.step(cmd)
    b.step(list(cmd.speed_radps))
    np.testing.assert_array_equal(a.state().p, b.state().p)
    strided = np.zeros(8)
    strided[::2] = cmd.speed_radps
    frozen = np.array(cmd.speed_radps)
    frozen.setflags(write=False)
    for given in (cmd.speed_radps, strided[::2], frozen, frozen.reshape(4, 1), tuple(frozen)):
        a.step(cmd)
        b.step(given)
        np.testing.assert_array_equal(a.state().p, b.state().p)
    with pytest.raises(TypeError, match="speed_cmd_radps"):
        a.step([1.0, 2.0, 3.0])
    # rotor_wrench is eq. (4): [tau; u_T]
    np.testing.assert_allclose(sim.rotor_wrench(speeds), [0, 0, 0, q.mass_kg * q.gravity_mps2], atol=1e-9)


def test_plant_accessors_and_faults():
    q = gf.ardrone()
    sp = gf.SimParams()
    sp.dt_s = 2e-3
    sp.motor_dynamics = False
    sim = gf.QuadrotorSim(q, sp)
    assert sim.params().dt_s == 2e-3 and not sim.params().motor_dynamics
    assert sim.plant().mass_kg == q.mass_kg
    np.testing.assert_array_equal(sim.rotor_effectiveness(), np.ones(4))
    sim.set_rotor_effectiveness([1.0, 0.5, 2.0, -1.0])
    np.testing.assert_array_equal(sim.rotor_effectiveness(), [1.0, 0.5, 1.0, 0.0])
    # on the ground with rotors stopped: rests there
    sim.reset(gf.RigidBodyState())
    sim.step(np.zeros(4))
    assert sim.in_ground_contact() and sim.state().p[2] == 0.0
    # step_wrench with ideal actuators: the weight holds the vehicle in the air
    sim.set_rotor_effectiveness(np.ones(4))
    sim.reset(hover_state())
    for _ in range(100):
        sim.step_wrench(gf.Wrench(q.mass_kg * q.gravity_mps2))
    np.testing.assert_allclose(sim.state().p, [0, 0, -5], atol=1e-9)
    # a constant external force accelerates it: a = f / m
    sim.reset(hover_state())
    sim.step_wrench(gf.Wrench(q.mass_kg * q.gravity_mps2), gf.ExternalWrench([q.mass_kg, 0, 0]))
    assert math.isclose(sim.state().v[0], 1.0 * sp.dt_s, rel_tol=1e-9)


# ---- controller ---------------------------------------------------------------------------


def test_controller_interface():
    q = gf.ardrone()
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    assert ctrl.mass_kg() == q.mass_kg
    assert ctrl.params().thrust_max_N > 0.0  # filled from the rotors
    x = hover_state()
    out = ctrl.update(x, gf.FlatReference(p=[0, 0, -5]))
    assert math.isclose(out.wrench.u_T_N, q.mass_kg * q.gravity_mps2, rel_tol=1e-12)
    np.testing.assert_allclose(out.wrench.tau_Nm, 0.0, atol=1e-12)
    assert out.status == gf.kStatusOk
    ctrl.set_mass(2.0)
    assert ctrl.mass_kg() == 2.0
    ctrl.set_mass(-1.0)  # ignored
    assert ctrl.mass_kg() == 2.0
    ctrl.set_achieved_thrust(12.5)
    assert ctrl.achieved_thrust_N() == 12.5
    cmd = gf.AllocationResult()
    cmd.achieved = gf.Wrench(11.0)
    ctrl.set_achieved_thrust(cmd)
    assert ctrl.achieved_thrust_N() == 11.0
    ctrl.set_achieved_thrust(9)
    assert ctrl.achieved_thrust_N() == 9.0
    with pytest.raises(TypeError, match="u_T_N"):
        ctrl.set_achieved_thrust("9")
    ctrl.set_compensation([0, 0, -1.0], [0, 0, 0])
    ctrl.update_outer(x, gf.FlatReference(p=[0, 0, -5]))
    out = ctrl.update_inner(x)
    assert math.isclose(out.wrench.u_T_N, 2.0 * q.gravity_mps2 - 1.0, rel_tol=1e-12)
    out = ctrl.update_attitude(x, np.eye(3), np.zeros(3), np.zeros(3), 10.0)
    assert math.isclose(out.wrench.u_T_N, 10.0, rel_tol=1e-12)
    bad = gf.RigidBodyState(p=[float("nan"), 0, 0])
    assert ctrl.update(bad, gf.FlatReference()).status & gf.kStatusNonfiniteState
    assert gf.GeometricController.check(q, gf.ControllerParams()) is None


# ---- trajectory ---------------------------------------------------------------------------


def test_min_jerk_passes_its_waypoints_at_rest_at_the_ends():
    t = [0.0, 2.0, 5.0, 6.5]
    p = [[0.0, 0.0, 0.0], [1.0, 2.0, -3.0], [4.0, 0.0, -1.0], [4.0, 1.0, -2.0]]
    yaw = [0.0, 0.5, 1.0, 0.2]
    traj = gf.MinJerkTrajectory(t, p, yaw)
    assert traj.num_waypoints() == 4 and traj.start_time() == 0.0 and traj.end_time() == 6.5
    assert traj.times() == t
    for tk, pk, yk in zip(t, p, yaw):
        r = traj.evaluate(tk)
        np.testing.assert_allclose(r.p, pk, atol=1e-12)
        assert abs(r.yaw - yk) < 1e-12
    for end in (0.0, 6.5):
        r = traj.evaluate(end)
        np.testing.assert_allclose(r.v, 0.0, atol=1e-12)
        np.testing.assert_allclose(r.a, 0.0, atol=1e-12)
    mid = traj.evaluate(1.0)
    assert np.linalg.norm(mid.v) > 0.1
    # the same from an (N, 3) array; before t_0 and after t_end the ends are held
    traj2 = gf.MinJerkTrajectory(np.array(t), np.array(p), np.array(yaw))
    np.testing.assert_array_equal(traj2.evaluate(3.3).p, traj.evaluate(3.3).p)
    np.testing.assert_array_equal(traj.evaluate(100.0).p, p[-1])
    np.testing.assert_array_equal(traj.evaluate(-1.0).v, 0.0)
    # yaw empty: zero throughout
    assert gf.MinJerkTrajectory([0.0, 1.0], [[0, 0, 0], [1, 0, 0]]).evaluate(0.5).yaw == 0.0


# ---- APF laws -----------------------------------------------------------------------------


def test_attractive_force_matches_the_paper_law_by_hand():
    k = gf.AttractiveParams(0.8, 1.0)
    # |e| = 5 >= d: f_b = k_a d e / |e|, eq. (17)
    np.testing.assert_allclose(gf.attractive_force([0, 0, 0], [3, 4, 0], k), [0.48, 0.64, 0.0], atol=1e-15)
    # |e| = 0.5 < d: f_a = k_a e, eq. (15)
    np.testing.assert_allclose(gf.attractive_force([1, 1, 1], [1.3, 1.0, 0.6], k), [0.24, 0.0, -0.32], atol=1e-15)
    # switch distance 2: k_a d e / |e|
    np.testing.assert_allclose(gf.attractive_force([0, 0, 0], [3, 4, 0], gf.AttractiveParams(0.8, 2.0)),
                               [0.96, 1.28, 0.0], atol=1e-15)
    assert math.isclose(gf.attractive_potential_quadratic([0, 0, 0], [3, 4, 0], 0.8), 10.0)
    assert math.isclose(gf.attractive_potential_conic([0, 0, 0], [3, 4, 0], 0.8), 4.0)
    assert math.isclose(gf.attractive_potential([0, 0, 0], [3, 4, 0], k), 0.8 * (5 - 0.5))
    assert math.isclose(gf.attractive_potential([0, 0, 0], [0.3, 0, 0.4], k), 0.5 * 0.8 * 0.25)


def test_repulsive_laws_by_hand():
    r = gf.RepulsiveParams(0.8, 2.5, 3)
    # eq. (19): k_r / gamma (1/eta - 1/eta_0)^gamma; eq. (20): k_r / eta^2 (1/eta - 1/eta_0)^(gamma-1)
    assert math.isclose(gf.repulsive_potential(1.0, r), 0.8 / 3 * 0.6 ** 3)
    assert math.isclose(gf.repulsive_magnitude(1.0, r), 0.8 * 0.6 ** 2)
    assert gf.repulsive_magnitude(3.0, r) == 0.0 and gf.repulsive_potential(3.0, r) == 0.0
    assert gf.repulsive_magnitude(0.0, r) == gf.repulsive_magnitude(gf.kDefaultEtaMin_m, r)
    o = gf.ObstacleInfluence(1.0, [1.0, 0.0, 0.0], False, r)
    np.testing.assert_allclose(gf.repulsive_force([0, 0, 0], o), [-0.8 * 0.36, 0, 0], atol=1e-15)
    ap = gf.ApfParams()
    tf = gf.total_force([0, 0, 0], [3, 4, 0], ap, [o])
    np.testing.assert_allclose(tf.attractive, gf.attractive_force([0, 0, 0], [3, 4, 0], ap.attractive))
    np.testing.assert_allclose(tf.total, tf.attractive + tf.repulsive)
    assert tf.obstacles_in_range == 1 and tf.min_eta_m == 1.0
    pts = gf.discretise_cylinder_surface(2.0, 0.0, 0.5, 2.0, 9, 3)
    assert len(pts) == 27
    src = gf.SurfacePointSource(np.array(pts), gf.RepulsiveParams(), 0.0)
    assert len(src.points()) == 27
    sf = gf.total_force([0.0, 0.0, -1.0], [3, 4, 0], ap, src)
    assert sf.obstacles_in_range > 0 and sf.repulsive[0] < 0.0


# ---- estimation ---------------------------------------------------------------------------


def test_butterworth():
    c = gf.butterworth_coefficients(2, 10.0)
    assert math.isclose(c[0], 100.0) and math.isclose(c[1], math.sqrt(2) * 10.0)
    K = gf.butterworth_gains(2, 10.0)
    np.testing.assert_allclose(gf.coefficients_from_gains(2, K[:2])[:2], c[:2])
    np.testing.assert_allclose(gf.gains_from_coefficients(2, c[:2])[:2], K[:2])
    assert gf.is_hurwitz(2, c[:2]) and not gf.is_hurwitz(3, [1.0, 1.0, 0.1])


def test_mass_estimator():
    p = gf.MassEstimatorParams()
    p.nominal_mass_kg = 1.5
    m = gf.MassEstimator(p)
    assert m.mass_kg() == 1.5 and not m.has_estimate()
    for _ in range(1000):
        m.update([0.0, 0.0, 0.2 * 9.81], 1e-3)
    assert m.converged() and m.has_estimate()
    assert math.isclose(m.mass_kg(), 1.7, rel_tol=1e-9)
    assert math.isclose(m.raw_mass_kg(), 1.7, rel_tol=1e-9)
    m.reset()
    assert m.mass_kg() == 1.5


@pytest.mark.parametrize("motor_lag", [False, True])
def test_wrench_estimator_converges_to_a_constant_external_force(motor_lag):
    q = gf.ardrone()
    sp = gf.SimParams()
    # Without the lag the command is what the rotors give over the step; with it, the estimator
    # is told the wrench of the rotor speeds at the sample (as the runner does).
    sp.motor_dynamics = motor_lag
    sim = gf.QuadrotorSim(q, sp)
    alloc = gf.Allocator(q)
    ctrl = gf.GeometricController(q, gf.ControllerParams())
    wp = gf.WrenchEstimatorParams()
    wp.mass_kg = q.mass_kg
    wp.inertia_kgm2 = q.inertia_kgm2
    wp.gravity_mps2 = q.gravity_mps2
    wp.order = 2
    wp.cutoff_radps = 10.0
    est = gf.WrenchEstimator(wp)
    assert est.order() == 2 and est.status() == gf.EstimatorStatus.kNotStarted
    np.testing.assert_allclose(est.gains()[:2], gf.butterworth_gains(2, 10.0)[:2])

    f_e = np.array([0.6, -0.4, 0.5])
    ext = gf.ExternalWrench(f_e, [0.0, 0.0, 0.0])
    x = gf.RigidBodyState(p=[0.0, 0.0, -5.0], rotor_speed_radps=alloc.allocate(gf.Wrench(q.mass_kg * G)).speed_radps)
    sim.reset(x)
    est.reset(x.v, x.omega, x.R)
    ref = gf.FlatReference(p=[0.0, 0.0, -5.0])
    dt = sp.dt_s
    for _ in range(4000):
        out = ctrl.update(sim.state(), ref)
        cmd = alloc.allocate(out.wrench)
        ctrl.set_achieved_thrust(cmd.achieved.u_T_N)
        sim.step(cmd, ext)
        x = sim.state()
        applied = alloc.wrench_from_speeds(x.rotor_speed_radps) if motor_lag else cmd.achieved
        inp = gf.WrenchEstimatorInput.from_state(x, applied)
        est.update(inp, dt)
    assert est.status() == gf.EstimatorStatus.kOk and est.rejected_samples() == 0
    f_hat = est.force_world_N()
    assert np.linalg.norm(f_hat - f_e) < 0.03 * np.linalg.norm(f_e), f_hat
    np.testing.assert_allclose(est.torque_body_Nm(), 0.0, atol=0.03 * np.linalg.norm(f_e))
    np.testing.assert_array_equal(est.wrench()[:3], f_hat)
    assert est.gamma(2).shape == (6,)
    with pytest.raises(IndexError):
        est.gamma(3)
    w = est.step(inp, float("nan"))
    assert est.status() == gf.EstimatorStatus.kInputRejected and est.rejected_samples() == 1
    np.testing.assert_array_equal(w[:3], f_hat)  # held
    assert est.params().order == 2


# ---- a whole flight from a Python loop ----------------------------------------------------


def fly_free_flight(duration_s=None):
    """The free_flight mission from a Python loop; returns the scenario and the plant."""
    sc = gf.load_scenario("free_flight.yaml")
    wps = sc.mission.waypoints
    traj = gf.MinJerkTrajectory([w.t_s for w in wps], [w.position_m for w in wps], [w.yaw_rad for w in wps])
    ctrl = gf.GeometricController(sc.vehicle, sc.controller)
    alloc = gf.Allocator(sc.vehicle)
    sim = gf.QuadrotorSim(sc.plant, sc.simulator)
    sim.reset(sc.start)
    dt = sc.simulator.dt_s
    assert dt == 1e-3 and sc.controller.outer_rate_hz == sc.controller.inner_rate_hz == 1000.0
    for k in range(int(round((duration_s or sc.duration_s) / dt))):
        out = ctrl.update(sim.state(), traj.evaluate(k * dt))
        cmd = alloc.allocate(out.wrench)
        ctrl.set_achieved_thrust(cmd.achieved.u_T_N)
        sim.step(cmd.speed_radps)
    return sc, sim


def test_free_flight_from_a_python_loop_ends_on_the_last_waypoint():
    sc, sim = fly_free_flight()
    assert np.linalg.norm(sim.state().p - np.asarray(sc.mission.waypoints[-1].position_m)) < 0.01


def test_python_loop_flies_as_the_cpp_runner():
    sc = gf.load_scenario("free_flight.yaml")
    flight = gf.run(sc)  # stops when the mission is done (t = 20 s)
    cols = flight.log_columns
    last = flight.log_array[-1]
    _, sim = fly_free_flight(last[cols.index("t_s")])
    x = sim.state()
    p_cpp = [last[cols.index(c)] for c in ("p_x_m", "p_y_m", "p_z_m")]
    v_cpp = [last[cols.index(c)] for c in ("v_x_mps", "v_y_mps", "v_z_mps")]
    np.testing.assert_allclose(x.p, p_cpp, rtol=0, atol=1e-8)
    np.testing.assert_allclose(x.v, v_cpp, rtol=0, atol=1e-8)


# ---- documentation ------------------------------------------------------------------------

CORE_CLASSES = ["Allocator", "AllocationResult", "GeometricController", "ControllerOutput", "QuadrotorSim",
                "WrenchEstimatorParams", "WrenchEstimatorInput", "WrenchEstimator", "EstimatorStatus",
                "MassEstimatorParams", "MassEstimator", "MinJerkTrajectory", "AttractiveParams", "RepulsiveParams",
                "ApfParams", "ObstacleInfluence", "ApfForce", "SurfacePointSource"]
CORE_FUNCTIONS = ["butterworth_gains", "butterworth_coefficients", "coefficients_from_gains",
                  "gains_from_coefficients", "is_hurwitz", "attractive_potential_quadratic",
                  "attractive_potential_conic", "attractive_potential", "attractive_force", "repulsive_potential",
                  "repulsive_magnitude", "repulsive_force", "total_force", "discretise_cylinder_surface"]


def described(doc, name):
    """The docstring's text beyond pybind11's signature lines."""
    lines = [ln.strip() for ln in (doc or "").splitlines() if ln.strip()]
    return [ln for ln in lines if not ln.startswith(name + "(") and ln != "Overloaded function."
            and not (ln[:1].isdigit() and ". " + name + "(" in ln)]


@pytest.mark.parametrize("name", CORE_CLASSES)
def test_every_class_method_and_field_is_documented(name):
    cls = getattr(gf, name)
    assert (cls.__doc__ or "").strip()
    undocumented = []
    for attr, v in vars(cls).items():
        if attr.startswith("_") and attr != "__init__" or attr in ("name", "value"):
            continue
        if attr == "__init__" and name == "EstimatorStatus":  # py::enum_'s own (from an int)
            continue
        if isinstance(v, property):
            if not (v.__doc__ or "").strip():
                undocumented.append(attr)
        elif callable(v) and not described(v.__doc__, attr):
            undocumented.append(attr)
    assert not undocumented


@pytest.mark.parametrize("name", CORE_FUNCTIONS)
def test_every_function_is_documented(name):
    assert described(getattr(gf, name).__doc__, name)
