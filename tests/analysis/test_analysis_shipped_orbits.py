"""The shipped periodic orbits are still periodic with the current code.

``cases/yokoyama2013_periodic.toml``, ``cases/senda2012_periodic.toml`` (quasi-steady) and
``cases/yokoyama2013_periodic_no_wake.toml`` (vortex lattice, lumped-vortex model), regenerated
by the ``papilio trim`` command in their headers, and ``cases/yokoyama2013_periodic_free_wake.toml``
(vortex lattice, free wake; found by a chain of searches, docs/periodic.md, "The free-wake
orbit"), start from their saved states; one period flown
from there must return within the periodicity tolerances of
:data:`papilio.analysis.periodic.STATE_SCALES` (the issue's: |d theta_t| <= 0.01 rad,
|d y| <= 0.5 mm, |d xdot|, |d ydot| <= 0.016 m/s, |d thetadot_t| <= 0.5 rad/s). One
period of the coarse lattice each (the fast check); the full re-trim is slow-marked.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from papilio.analysis.orbit import PeriodicOrbit
from papilio.analysis.periodic import periodicity_error

CASES = Path(__file__).resolve().parents[2] / "cases"
SHIPPED = [p for p in ("yokoyama2013_periodic", "senda2012_periodic",
                       "yokoyama2013_periodic_no_wake", "yokoyama2013_periodic_free_wake")
           if (CASES / f"{p}.toml").is_file()]
#: The orbits whose recorded trim re-runs within the slow suite's budget (the free-wake orbit
#: took a chain of searches of about an hour: it is checked by the periodicity test only).
RETRIMMED = [p for p in SHIPPED if p != "yokoyama2013_periodic_free_wake"]


# the free-wake orbit's period (a free wake of a full period, 5 s) in CI's slow step
@pytest.mark.parametrize("name", [pytest.param(p, marks=pytest.mark.slow)
                                  if p == "yokoyama2013_periodic_free_wake" else p
                                  for p in SHIPPED])
def test_shipped_orbit_is_periodic(name: str) -> None:
    orbit = PeriodicOrbit.load(CASES / f"{name}.toml")
    err = periodicity_error(orbit.period_map(), orbit.x0, periods=1)[0]
    assert np.all(np.abs(err) <= 1.0), dict(zip(orbit.state_names, err, strict=True))


@pytest.mark.slow
@pytest.mark.parametrize("name", RETRIMMED)
def test_shipped_orbit_trim_is_reproducible(name: str) -> None:
    """Re-running the recorded trim from the source case finds the shipped orbit again."""
    from papilio.analysis.trim import find_periodic_orbit
    from papilio.io.case import load_case

    record = json.loads((CASES / f"{name}.json").read_text())
    source = load_case(Path(record["case"]) if Path(record["case"]).is_absolute()
                       else CASES.parent / record["case"])
    res = find_periodic_orbit(source, tuple(record["parameters"]),
                              tolerance=record["tolerance"],
                              max_iterations=record.get("max_iterations", 40),
                              jacobian_refresh=record.get("jacobian_refresh", 3),
                              parameter_bound=record.get("parameter_bound", 0.35))
    assert res.converged
    shipped = np.array(list(record["parameters"].values()))
    np.testing.assert_allclose(res.p0, shipped, atol=0.02)
