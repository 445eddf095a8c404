"""Campaigns (geoflight.campaign, docs/campaigns.md): a small campaign on this machine, resumed
without flying anything twice; the same campaign through a real Dask scheduler and two worker
processes, one of them killed mid-campaign, giving the same table; failures kept and replayed
by uav_sim with the same summary; and bad campaign files named by file, line, column and key."""

import csv
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

import geoflight
from geoflight import campaign

DATA = geoflight.data_directory()
CLOCK = {"wall_time_s", "real_time_factor", "control_step_us", "lidar_scan_us", "map_update_us", "apf_query_us"}


def write(tmp_path, text, name="c.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def table(out):
    """results.csv as {flight_id: row} without the wall-clock columns."""
    with open(os.path.join(out, "results.csv")) as f:
        return {r["flight_id"]: {k: v for k, v in r.items() if k not in CLOCK} for r in csv.DictReader(f)}


# Offline flights of the Gazebo world: a 2 x 2 grid over k_a and eta_0 with two noise seeds, one
# of the configurations (k_a = 40) failing: 8 flights of about 0.1 s each.
SMALL = f"""name: small
scenario: {DATA}/gazebo_offline.yaml
set:
  faults.state_noise.position_sigma_m: 0.01
grid:
  mission.apf.k_a: [0.5, 40]
  mission.apf.eta0_m: [1.5, 2.5]
seeds:
  simulator.seed: [1, 2]
"""


def test_a_local_campaign_records_every_flight_once_and_resumes(tmp_path):
    c = campaign.load_campaign(write(tmp_path, SMALL))
    flights = c.flights()
    assert len(flights) == 8 and len({f[0] for f in flights}) == 8
    out = str(tmp_path / "out")
    records = campaign.run_campaign(c, out, progress=False)
    assert len(records) == 8
    t = table(out)
    assert len(t) == 8
    # Each row is the flight its overrides fly, through the package as through uav_sim.
    one = next(f for f in flights if f[1] == {"mission.apf.k_a": 0.5, "mission.apf.eta0_m": 2.5})
    direct = geoflight.load_scenario(one[4], one[3]).run().summary
    row = t[one[0]]
    for k in ("status", "min_clearance_m", "rms_position_error_m", "sim_time_s"):
        assert row[k] == str(direct[k]), k
    assert row["simulator.seed"] == str(one[2]["simulator.seed"])
    # Success rates per configuration, with the Wilson interval, in the report.
    report = open(os.path.join(out, "report.md")).read()
    assert "| k_a=0.5, eta0_m=1.5 | 2 | 2 | 1.000 |" in report
    for png in ("success_rate.png", "clearance.png"):
        assert os.path.getsize(os.path.join(out, png)) > 5000
    assert os.path.exists(os.path.join(out, "results.parquet"))
    pandas = pytest.importorskip("pandas")
    assert len(pandas.read_parquet(os.path.join(out, "results.parquet"))) == 8

    # Again: nothing flies, nothing is recorded twice, the same table.
    before = open(os.path.join(out, "flights.jsonl")).read()
    campaign.run_campaign(c, out, progress=False)
    assert open(os.path.join(out, "flights.jsonl")).read() == before
    # A campaign cut short (two records lost, the last line cut mid-write) flies only those again.
    lines = before.splitlines(keepends=True)
    with open(os.path.join(out, "flights.jsonl"), "w") as f:
        f.writelines(lines[:5])
        f.write(lines[5][:40])
    campaign.run_campaign(c, out, progress=False)
    assert table(out) == t
    with open(os.path.join(out, "flights.jsonl")) as f:
        ids = [json.loads(line)["flight_id"] for line in f if line.strip().endswith("}")]
    assert sorted(ids) == sorted(t) and len(ids) == 8


def test_a_failed_flight_is_kept_and_uav_sim_replays_it_with_the_same_summary(tmp_path):
    c = campaign.load_campaign(write(tmp_path, SMALL))
    out = str(tmp_path / "out")
    records = campaign.run_campaign(c, out, progress=False)
    failed = [r for r in records if r["summary"]["status"] != "success"]
    assert failed, "k_a = 40 is expected to fail in the Gazebo world"
    report = open(os.path.join(out, "report.md")).read()
    assert "## Failures" in report and failed[0]["flight_id"] in report
    uav_sim = os.environ.get("GEOFLIGHT_UAV_SIM")
    if not uav_sim:
        pytest.skip("GEOFLIGHT_UAV_SIM not set")
    for rec in failed:
        d = os.path.join(out, "failures", rec["flight_id"])
        assert os.path.exists(os.path.join(d, "log.csv"))
        replay = str(tmp_path / ("replay_" + rec["flight_id"]))
        subprocess.run([uav_sim, "--quiet", "--scenario", os.path.join(d, "scenario.yaml"), "--out", replay],
                       check=False)
        with open(os.path.join(replay, "summary.json")) as f:
            again = json.load(f)
        kept = {k: v for k, v in rec["summary"].items() if k not in CLOCK}
        assert {k: v for k, v in again.items() if k not in CLOCK} == kept
        with open(os.path.join(d, "log.csv")) as a, open(os.path.join(replay, "log.csv")) as b:
            assert a.read() == b.read()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def dask_bin(name):
    p = os.path.join(os.path.dirname(sys.executable), name)
    return p if os.path.exists(p) else shutil.which(name)


def test_a_dask_cluster_with_a_worker_killed_gives_the_same_table(tmp_path):
    pytest.importorskip("distributed")
    # Online flights of generated cities (2-4 s each): long enough to kill a worker mid-flight.
    text = f"""name: cities
scenario: {DATA}/generated_city.yaml
seeds:
  generate.seed: {{first: 1, count: 6}}
"""
    c = campaign.load_campaign(write(tmp_path, text))
    local = str(tmp_path / "local")
    campaign.run_campaign(c, local, progress=False)

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    logs = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([dask_bin("dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--no-dashboard"], stdout=logs, stderr=logs, env=env)]
    try:
        time.sleep(2.0)
        workers = [subprocess.Popen([dask_bin("dask"), "worker", address, "--nthreads", "1", "--nworkers", "1",
                                     "--no-dashboard", "--memory-limit", "0"], stdout=logs, stderr=logs, env=env,
                                    start_new_session=True) for _ in range(2)]
        procs += workers
        from dask.distributed import Client

        with Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        cluster = str(tmp_path / "cluster")
        killed = []

        def kill_one_when_a_flight_is_recorded():
            path = os.path.join(cluster, "flights.jsonl")
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:
                if os.path.exists(path) and open(path).read().count("\n") >= 1:
                    os.killpg(workers[0].pid, signal.SIGKILL)  # the nanny and its worker process
                    killed.append(time.monotonic())
                    return
                time.sleep(0.05)

        killer = threading.Thread(target=kill_one_when_a_flight_is_recorded)
        killer.start()
        records = campaign.run_campaign(c, cluster, scheduler=address, progress=False)
        killer.join()
        assert killed, "the campaign ended before a worker could be killed"
        assert len(records) == 6
        assert table(cluster) == table(local)
        with open(os.path.join(cluster, "flights.jsonl")) as f:
            ids = [json.loads(line)["flight_id"] for line in f]
        assert len(ids) == len(set(ids)) == 6
    finally:
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGKILL) if p in procs[1:] else p.kill()
            except (ProcessLookupError, PermissionError):
                pass
            p.wait()
        logs.close()


@pytest.mark.parametrize("text, message", [
    ("scenario: free_flight.yaml\ngrid: {mission.apf.k_a: 3}\n", r"c.yaml:2:25: key 'grid.mission.apf.k_a': expected a non-empty list"),
    ("scenario: free_flight.yaml\nrepetition: 3\n", r"c.yaml:2:1: key 'repetition': unknown key"),
    ("grid: {x: [1]}\n", r"key 'scenario': expected the base scenario file"),
    ("scenario: free_flight.yaml\nseeds: {simulator.seed: {first: 1}}\n", r"c.yaml:2:25: key 'seeds.simulator.seed'"),
    ("scenario: free_flight.yaml\nrepetitions: 0\n", r"c.yaml:2:14: key 'repetitions': expected a whole number"),
    ("scenario: free_flight.yaml\nkeep: {failed_logs: maybe}\n", r"key 'keep.failed_logs': expected true or false"),
    ("scenario: free_flight.yaml\ngrid: {controller.K_q: [1]}\n", r"c.yaml:2:7: a flight of this campaign does not load: .*controller.K_q"),
    ("scenario: free_flight.yaml\ngrid: {controller.K_p: [[1, 2]]}\n", r"does not load: .*controller.K_p"),
    ("scenario: nowhere.yaml\n", r"does not load: .*nowhere.yaml"),
    ("scenario: [free_flight.yaml, free_flight.yaml]\n", r"c.yaml:1:11: key 'scenario': expected a scenario file name, or a list"),
    ("scenario: [free_flight.yaml\n", r"c.yaml:2:1: not valid YAML"),
    ("- scenario\n", r"c.yaml:1:1: expected a mapping"),
])
def test_bad_campaign_files_name_the_file_line_column_and_key(tmp_path, text, message):
    path = write(tmp_path, text)
    with pytest.raises(campaign.CampaignError, match=message):
        campaign.load_campaign(path)
    r = subprocess.run([sys.executable, "-m", "geoflight.campaign", path, "--out", str(tmp_path / "o")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.startswith("geoflight.campaign: "), r.stderr


def test_a_campaign_over_several_scenarios_flies_each_configuration_on_each(tmp_path):
    text = f"""scenario: [{DATA}/gazebo_offline.yaml, {DATA}/simulink_offline.yaml]
set: {{plant.actuators: rotors}}
grid:
  faults.rotors: [[], [{{rotor: 1, effectiveness: 0.6, start_s: 10}}]]
"""
    c = campaign.load_campaign(write(tmp_path, text))
    flights = c.flights()
    assert len(flights) == 4 and len({f[0] for f in flights}) == 4
    out = str(tmp_path / "out")
    campaign.run_campaign(c, out, progress=False)
    rows = table(out)
    assert sorted(r["scenario"] for r in rows.values()) == ["gazebo_offline"] * 2 + ["simulink_offline"] * 2
    assert {r["configuration"] for r in rows.values()} == {
        "gazebo_offline: rotors=[]", 'gazebo_offline: rotors=[{"rotor": 1, "effectiveness": 0.6, "start_s": 10}]',
        "simulink_offline: rotors=[]", 'simulink_offline: rotors=[{"rotor": 1, "effectiveness": 0.6, "start_s": 10}]'}
    for f in flights:
        expected = geoflight.load_scenario(f[4], f[3]).run().summary
        assert rows[f[0]]["min_clearance_m"] == str(expected["min_clearance_m"])


def test_the_shipped_campaigns_load():
    for name in ("paper_apf_gains.yaml", "generated_cities.yaml", "faults.yaml", "lidar_faults.yaml"):
        c = campaign.load_campaign(os.path.join(DATA, "campaigns", name))
        assert c.flights()
    assert len(campaign.load_campaign(os.path.join(DATA, "campaigns", "generated_cities.yaml")).flights()) == 100


def test_wilson_interval():
    lo, hi = campaign.wilson(8, 10)
    assert lo == pytest.approx(0.4902, abs=1e-4) and hi == pytest.approx(0.9433, abs=1e-4)
    for n in range(1, 200):  # the ends exactly, and the rate always inside its interval
        assert campaign.wilson(0, n)[0] == 0.0 and campaign.wilson(n, n)[1] == 1.0
        for s in range(n + 1):
            lo, hi = campaign.wilson(s, n)
            assert lo <= s / n <= hi
