"""geoflight: SO(3) geometric control, momentum-based estimation of external wrenches and
artificial-potential-field obstacle avoidance for quadrotors, from Python.

Frames and units as in the C++ library: world NED, body FRD, SI units (the unit is in the
name: ``mass_kg``, ``rate_hz``). Everything runs in the compiled extension; this package adds
only conveniences around it (docs/python.md).

    import geoflight
    sc = geoflight.load_scenario("city.yaml", {"controller.gains.K_p": [5, 5, 5]})
    flight = geoflight.run(sc, progress=True)
    flight.summary["status"], flight.log["p_x_m"]
"""

import os as _os

# An installed wheel carries the scenarios and meshes; bare names resolve there unless the
# user points GEOFLIGHT_DATA_DIR elsewhere.
_data = _os.path.join(_os.path.dirname(__file__), "data")
if _os.path.isdir(_data):
    _os.environ.setdefault("GEOFLIGHT_DATA_DIR", _data)

from ._geoflight import *  # noqa: E402,F401,F403
from ._geoflight import FlightResult, ScenarioError, load_scenario, run  # noqa: E402,F401

__version__ = "0.1.0"


def fly(scenario, overrides=None, duration_s=None, progress=None):
    """Loads a scenario (a path or a bare name from the data directory) with `overrides`
    {key.path: value} and flies it; returns its FlightResult."""
    return run(load_scenario(scenario, overrides), duration_s=duration_s, progress=progress)


def _to_dataframe(self):
    """The log as a pandas DataFrame, one column per log.csv column (needs pandas)."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError("FlightResult.to_dataframe needs pandas: pip install pandas") from e
    return pandas.DataFrame(self.log_array, columns=self.log_columns)


FlightResult.to_dataframe = _to_dataframe
