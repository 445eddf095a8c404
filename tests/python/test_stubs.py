"""The type stubs shipped in the package (python/geoflight/_geoflight.pyi, for editors'
completion) are those pybind11-stubgen makes of the module as built: regenerate them with
    pybind11-stubgen geoflight._geoflight -o python
after changing the bindings."""

import os
import subprocess
import sys

import pytest

import geoflight

SHIPPED = os.path.join(os.path.dirname(geoflight.__file__), "_geoflight.pyi")


def test_the_shipped_stubs_match_the_module(tmp_path):
    pytest.importorskip("pybind11_stubgen")
    r = subprocess.run([sys.executable, "-m", "pybind11_stubgen", "geoflight._geoflight", "-o", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "ERROR" not in r.stderr, r.stderr
    with open(tmp_path / "geoflight" / "_geoflight.pyi") as f:
        fresh = f.read()
    with open(SHIPPED) as f:
        shipped = f.read()
    assert fresh == shipped, "the bindings changed: regenerate python/geoflight/_geoflight.pyi (see this file)"


def test_every_public_name_has_a_docstring():
    for name in dir(geoflight._geoflight):
        if name.startswith("_") or name.startswith("kStatus") or name.startswith("k"):
            continue
        obj = getattr(geoflight._geoflight, name)
        if callable(obj):
            assert obj.__doc__ and obj.__doc__.strip(), name
