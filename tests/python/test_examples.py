"""The examples under examples/python run and do what their docstrings say."""

import csv
import os
import subprocess
import sys

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python")


def run_example(name, *args, cwd):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], capture_output=True, text=True, cwd=cwd)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_the_gain_sweep_writes_one_row_per_value_and_a_stiffer_loop_tracks_closer(tmp_path):
    out = run_example("gain_sweep.py", "--values", "2", "6", "12", "--out", str(tmp_path), cwd=tmp_path)
    assert "wrote" in out
    with open(tmp_path / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [float(r["controller.K_p"]) for r in rows] == [2.0, 6.0, 12.0]
    assert all(r["status"] == "success" for r in rows)
    rms = [float(r["rms_position_error_m"]) for r in rows]
    assert rms[0] > rms[1] > rms[2] > 0.0
