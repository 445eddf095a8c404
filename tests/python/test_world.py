"""Scenarios and flights from Python against uav_sim: the same files give the same summary, the
same log and the same error messages; flights in threads give the results of sequential ones."""

import copy
import json
import math
import os
import re
import shutil
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import geoflight

# Keys of summary.json that are wall-clock measurements, different on every run.
TIMING_KEYS = {"wall_time_s", "real_time_factor", "control_step_us", "lidar_scan_us", "map_update_us", "apf_query_us"}

GOOD = """frame: NED
vehicle:
  mass_kg: 1.52
controller:
  K_p: [6, 6, 6]
simulator:
  duration_s: 1
mission:
  type: waypoints
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 1, position_m: [0, 0, -1]}
"""


@pytest.fixture(scope="session")
def uav_sim():
    path = os.environ.get("GEOFLIGHT_UAV_SIM") or shutil.which("uav_sim")
    if not path:
        pytest.skip("uav_sim not found: set GEOFLIGHT_UAV_SIM to the built binary (scripts/test.sh does)")
    return path


def uav_sim_run(uav_sim, scenario, out_dir, *extra):
    return subprocess.run([uav_sim, "--quiet", "--scenario", str(scenario), "--out", str(out_dir), *extra],
                          capture_output=True, text=True)


def without_timing(summary):
    return {k: v for k, v in summary.items() if k not in TIMING_KEYS}


# ---- the same flight as uav_sim -------------------------------------------------------------

@pytest.mark.parametrize("name", ["free_flight.yaml", "city.yaml"])
def test_a_flight_gives_uav_sims_summary_and_log(uav_sim, tmp_path, name):
    r = uav_sim_run(uav_sim, name, tmp_path / "cli")
    assert r.returncode in (0, 1), r.stderr
    flight = geoflight.fly(name)
    with open(tmp_path / "cli" / "log.csv") as f:
        cli_log = f.read()
    with open(tmp_path / "cli" / "summary.json") as f:
        cli_summary = json.load(f)
    assert flight.log_csv == cli_log
    assert without_timing(flight.summary) == without_timing(cli_summary)
    assert set(flight.summary) == set(cli_summary)
    # The numbers are those of the file, column for column.
    header = cli_log.split("\n", 1)[0].split(",")
    assert flight.log_columns == header
    table = np.loadtxt(tmp_path / "cli" / "log.csv", delimiter=",", skiprows=1, ndmin=2)
    np.testing.assert_array_equal(flight.log_array, table)
    for i, column in enumerate(header):
        np.testing.assert_array_equal(flight.log[column], table[:, i])
    # The writer is uav_sim's: the same files, byte for byte (summary.json up to its timings).
    flight.write(str(tmp_path / "py"))
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    for f in os.listdir(tmp_path / "cli"):
        if f != "summary.json":
            assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f


def test_online_missions_return_the_map_and_the_lidar_returns(tmp_path, uav_sim):
    flight = geoflight.fly("gazebo_online.yaml", duration_s=4.0)
    voxels, hits = flight.map_voxels, flight.lidar_hits
    assert voxels.ndim == 2 and voxels.shape[1] == 3 and len(voxels) > 100
    assert hits.ndim == 2 and hits.shape[1] == 3 and len(hits) > 100
    assert flight.summary["occupied_voxels"] == len(voxels)
    uav_sim_run(uav_sim, "gazebo_online.yaml", tmp_path, "--duration", "4")
    np.testing.assert_allclose(voxels, np.loadtxt(tmp_path / "map_voxels.csv", delimiter=",", skiprows=1), atol=5e-5)


def test_the_log_as_a_dataframe():
    pandas = pytest.importorskip("pandas")
    flight = geoflight.fly("free_flight.yaml", duration_s=2.0)
    df = flight.to_dataframe()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == flight.log_columns
    np.testing.assert_array_equal(df["p_z_m"].to_numpy(), flight.log["p_z_m"])


# ---- scenarios as objects -------------------------------------------------------------------

def test_overrides_take_the_keys_and_values_of_set(uav_sim, tmp_path):
    overrides = {"controller.K_p": [4, 4, 5], "vehicle.mass_kg": 1.6, "mission.waypoints.1.t_s": 5,
                 "simulator.duration_s": "6"}
    sc = geoflight.load_scenario("free_flight.yaml", overrides)
    np.testing.assert_array_equal(sc.controller.gains.K_p, [4, 4, 5])
    assert sc.vehicle.mass_kg == 1.6 and sc.duration_s == 6.0
    assert sc.mission.waypoints[1].t_s == 5.0
    sets = ["--set", "controller.K_p=[4, 4, 5]", "--set", "vehicle.mass_kg=1.6", "--set", "mission.waypoints.1.t_s=5",
            "--set", "simulator.duration_s=6"]
    uav_sim_run(uav_sim, "free_flight.yaml", tmp_path, *sets)
    assert sc.run().log_csv == (tmp_path / "log.csv").read_text()


def test_attributes_read_and_write_the_scenario():
    sc = geoflight.load_scenario("free_flight.yaml")
    assert sc.mission.type == "waypoints" and sc.source_file.endswith("free_flight.yaml")
    sc.controller.gains.K_p[2] = 9.0  # a NumPy view into the scenario: writes through
    assert sc.controller.gains.K_p[2] == 9.0
    sc.vehicle.rotors[0].c_T = 9e-6
    assert sc.vehicle.rotors[0].c_T == 9e-6
    sc.duration_s = 3.0
    flight = sc.run()
    assert flight.summary["duration_s"] == pytest.approx(3.0)
    other = copy.deepcopy(sc)
    other.duration_s = 1.0
    assert sc.duration_s == 3.0


@pytest.mark.parametrize("name,key,attribute,value", [
    ("dynamic_apf.yaml", "mission.apf.k_a", "mission.dynamic.apf.attractive.k_a", 1.2),
    ("gazebo_online.yaml", "mission.online.mode", "mission.online.apf.mode", "point_sum"),
    ("gazebo_online.yaml", "lidar.rate_hz", "mission.online.lidar.rate_hz", 20.0),
    ("gazebo_online.yaml", "map.clear_range_m", "mission.online.map.clear_range_m", 4.0),
])
def test_an_attribute_set_flies_as_the_same_override(name, key, attribute, value):
    by_override = geoflight.load_scenario(name, {key: value, "simulator.duration_s": 3})
    by_attribute = geoflight.load_scenario(name, {"simulator.duration_s": 3})
    *path, last = attribute.split(".")
    section = by_attribute
    for part in path:
        section = getattr(section, part)
    assert getattr(section, last) != value
    setattr(section, last, value)
    assert by_attribute.run().log_csv == by_override.run().log_csv


def test_a_changed_attribute_is_checked_when_the_flight_is_set_up():
    sc = geoflight.load_scenario("free_flight.yaml")
    sc.vehicle.mass_kg = -1.0
    with pytest.raises(geoflight.ScenarioError, match="mass_kg must be a positive number"):
        sc.run()
    with pytest.raises(ValueError):
        sc.mission.type = "teleport"


# ---- bad input: uav_sim's messages ----------------------------------------------------------

def replace(text, old, new):
    assert old in text
    return text.replace(old, new, 1)


ROTORS_IN_A_ROW = "  rotors: [{angle_deg: 0}, {angle_deg: 0}, {angle_deg: 0}, {angle_deg: 0}]\n"
BAD_FILES = {
    "unknown key": replace(GOOD, "  mass_kg: 1.52", "  mass_kgg: 1.52"),
    "wrong type": replace(GOOD, "mass_kg: 1.52", "mass_kg: heavy"),
    "wrong type (list)": replace(GOOD, "K_p: [6, 6, 6]", "K_p: 6"),
    "list length": replace(GOOD, "K_p: [6, 6, 6]", "K_p: [6, 6]"),
    "out of range": replace(GOOD, "mass_kg: 1.52", "mass_kg: -1"),
    "non-finite": replace(GOOD, "mass_kg: 1.52", "mass_kg: .nan"),
    "missing required": replace(GOOD, "  type: waypoints\n", ""),
    "missing frame": replace(GOOD, "frame: NED\n", ""),
    "wrong frame": replace(GOOD, "frame: NED", "frame: ENU"),
    "bad choice": replace(GOOD, "type: waypoints", "type: teleport"),
    "waypoint time order": replace(GOOD, "{t_s: 1,", "{t_s: 0,"),
    "start below ground": GOOD + "start:\n  position_m: [0, 0, 3]\n",
    "altimeter cone": GOOD + "altimeter:\n  half_cone_deg: 90\n",
    "unknown top-level key": GOOD + "bogus: 1\n",
    "inertia not positive definite": replace(GOOD, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n  inertia_kgm2: [0.03, -0.04, 0.09]\n"),
    "plant inertia not symmetric": GOOD + "plant:\n  inertia_kgm2: [0.03, 0.01, 0, 0, 0.04, 0, 0, 0, 0.09]\n",
    "singular rotor layout": replace(GOOD, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n" + ROTORS_IN_A_ROW),
    "rotor speeds": replace(GOOD, "  mass_kg: 1.52\n", "  mass_kg: 1.52\n  rotor: {speed_min_radps: 5000}\n"),
    "missing mesh": GOOD + "obstacles:\n  - {type: mesh, file: no_such_mesh.obj}\n",
    "broken yaml": "frame: NED\nmission: [unclosed\n",
}
BAD_OVERRIDES = {
    "vehicle.mass_kg=heavy": {"vehicle.mass_kg": "heavy"},
    "mission.waypoints.1.t_s=-5": {"mission.waypoints.1.t_s": -5},
    "start.position_m=[0, 0]": {"start.position_m": [0, 0]},
    "controller.K_pp=[1, 1, 1]": {"controller.K_pp": [1, 1, 1]},
    "mission.waypoints.7.t_s=1": {"mission.waypoints.7.t_s": 1},
    "vehicle.mass_kg=[1, 2]": {"vehicle.mass_kg": [1, 2]},
}


def python_error(fn):
    try:
        fn()
    except geoflight.ScenarioError as e:
        assert isinstance(e, ValueError)
        return str(e)
    pytest.fail("no ScenarioError raised")


def cli_error(uav_sim, tmp_path, path, *extra):
    r = uav_sim_run(uav_sim, path, tmp_path / "out", *extra)
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("uav_sim: ")
    return r.stderr[len("uav_sim: "):].rstrip("\n")


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_a_bad_file_raises_uav_sims_message(uav_sim, tmp_path, case):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_FILES[case])
    expected = cli_error(uav_sim, tmp_path, path)

    def load_and_fly():
        geoflight.load_scenario(str(path)).run()

    got = python_error(load_and_fly)
    if case == "missing mesh":
        # The places tried end with each program's own install directory (uav_sim's prefix,
        # the wheel's build prefix); the rest of the message is the same.
        got, expected = (re.sub(r", '[^']*/share/geoflight/no_such_mesh\.obj'", "", m) for m in (got, expected))
    assert got == expected
    assert str(path) in expected


@pytest.mark.parametrize("spec", sorted(BAD_OVERRIDES))
def test_a_bad_override_raises_uav_sims_message(uav_sim, tmp_path, spec):
    path = tmp_path / "good.yaml"
    path.write_text(GOOD)
    expected = cli_error(uav_sim, tmp_path, path, "--set", spec)
    assert python_error(lambda: geoflight.load_scenario(str(path), BAD_OVERRIDES[spec])) == expected


def test_a_missing_file_raises_uav_sims_message(uav_sim, tmp_path):
    expected = cli_error(uav_sim, tmp_path, "/nonexistent.yaml")
    assert python_error(lambda: geoflight.load_scenario("/nonexistent.yaml")) == expected


def test_overrides_must_be_a_dict():
    with pytest.raises(TypeError):
        geoflight.load_scenario("free_flight.yaml", ["vehicle.mass_kg=2"])


# ---- threads, progress, interrupts ----------------------------------------------------------

def test_flights_in_threads_give_the_sequential_results():
    names = ["gazebo_offline.yaml", "dynamic_apf.yaml", "free_flight.yaml", "mass_estimation.yaml"]
    scenarios = [geoflight.load_scenario(n) for n in names]
    t0 = time.perf_counter()
    sequential = [sc.run() for sc in scenarios]
    t_sequential = time.perf_counter() - t0
    parallel = [None] * len(names)

    def fly(i):
        parallel[i] = scenarios[i].run()

    threads = [threading.Thread(target=fly, args=(i,)) for i in range(len(names))]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    t_parallel = time.perf_counter() - t0
    for s, p in zip(sequential, parallel):
        assert p.log_csv == s.log_csv
        assert without_timing(p.summary) == without_timing(s.summary)
    print(f"4 flights: sequential {t_sequential:.3f} s, 4 threads {t_parallel:.3f} s")


def test_the_log_formatted_in_the_loop_is_the_log_of_the_log_thread():
    # log_thread=False (what the campaigns use) formats each row in the loop: the same text.
    sc = geoflight.load_scenario("gazebo_offline.yaml", {"simulator.duration_s": 4})
    threaded, in_loop = sc.run(), geoflight.run(sc, log_thread=False)
    assert in_loop.log_csv == threaded.log_csv and threaded.log_csv.count("\n") > 100
    assert without_timing(in_loop.summary) == without_timing(threaded.summary)


def test_four_threads_load_and_fly_the_same_scenario_alike():
    results = [None] * 4

    def fly(i):
        results[i] = geoflight.fly("gazebo_offline.yaml", {"simulator.duration_s": 4}).log_csv

    threads = [threading.Thread(target=fly, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(r == results[0] for r in results) and results[0]


def test_progress_reports_rising_fractions_up_to_one():
    seen = []
    geoflight.fly("free_flight.yaml", progress=seen.append)
    assert seen[-1] == 1.0 and len(seen) >= 50
    assert all(b >= a for a, b in zip(seen, seen[1:]))


def test_an_exception_in_the_progress_callback_abandons_the_flight(tmp_path):
    class Stop(Exception):
        pass

    def stop_at_half(f):
        if f > 0.5:
            raise Stop()

    with pytest.raises(Stop):
        geoflight.fly("city.yaml", progress=stop_at_half)


def test_ctrl_c_interrupts_a_long_flight(tmp_path):
    script = (
        "import geoflight, sys\n"
        "try:\n"
        "    geoflight.fly('city.yaml', {'simulator.duration_s': 3000, 'mission.stop_when_done': False})\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted'); sys.exit(3)\n"
    )
    p = subprocess.Popen([os.sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, cwd=tmp_path)
    time.sleep(4.0)
    t0 = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3 and "interrupted" in out
    assert time.perf_counter() - t0 < 5.0


def test_writing_leaves_whole_files_or_an_error(tmp_path):
    flight = geoflight.fly("free_flight.yaml", duration_s=1.0)
    flight.write(str(tmp_path))
    assert sorted(os.listdir(tmp_path)) == ["log.csv", "scene.json", "summary.json"]  # no temporaries left
    assert (tmp_path / "log.csv").read_text() == flight.log_csv
    with pytest.raises(RuntimeError, match="cannot"):
        flight.write(str(tmp_path / "log.csv" / "x"))  # a file where the directory should be


def test_a_generated_world_is_drawn_per_seed_and_its_resolved_file_flies_it_again(tmp_path):
    a = geoflight.load_scenario("generated_forest.yaml", {"generate.seed": 8})
    assert a.world_seed == 8 and geoflight.load_scenario("free_flight.yaml").world_seed is None
    b = geoflight.load_scenario("generated_forest.yaml", {"generate.seed": 9})
    assert a.obstacle_names and not np.array_equal(a.mission.goals, b.mission.goals)
    path = tmp_path / "drawn.yaml"
    path.write_text(a.resolved_yaml)
    again = geoflight.load_scenario(str(path))
    assert again.world_seed is None and again.obstacle_names == a.obstacle_names
    assert np.array_equal(again.mission.goals, a.mission.goals) and again.duration_s == a.duration_s
    fa, fb = a.run(duration_s=3.0), again.run(duration_s=3.0)
    assert fa.log_csv == fb.log_csv
    assert fa.summary["world_seed"] == 8 and fb.summary["world_seed"] is None
    with pytest.raises(geoflight.ScenarioError, match="key 'generate.seed'"):
        geoflight.load_scenario("generated_forest.yaml", {"generate.seed": -1})


def test_data_directory_holds_the_shipped_scenarios():
    names = os.listdir(geoflight.data_directory())
    for n in ["city.yaml", "free_flight.yaml", "gazebo_online.yaml"]:
        assert n in names
    assert not math.isnan(geoflight.load_scenario("city.yaml").duration_s)
