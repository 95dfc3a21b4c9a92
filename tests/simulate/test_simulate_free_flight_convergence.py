"""Convergence of the shipped free flight (cases/yokoyama2013_free_flight.toml) in the step and
the mesh, through its first free flap.

Slow (free flights on 6 x 12 to 18 x 36 panels per wing): CI's second step. What holds and
what does not is measured in docs/aerodynamics.md ("Free flight of individual B" and "The
first free flap: convergence and causes"): on the case mesh the step no longer matters (pitch
at T within 0.05 rad, height within 2 mm from 100 to 200 steps per flap); with the mesh the
pitch converges at first order only (0.09 and 0.06 rad at T/2 for 4 x 8 -> 6 x 12 -> 9 x 18)
while the height is converged to 2 mm. On 12 x 24 panels at 200 steps per flap the flight meets
the issue's convergence target at T (0.05 rad, 2 mm) for a halved step and a 1.5 times finer
mesh: test_simulate_free_flight_converged_step.py and ..._converged_mesh.py (two files, so that
pytest-xdist's --dist loadfile runs the two long flights on different workers).
"""

from __future__ import annotations

import tomllib

import pytest
from simulate_helpers import FREE_FLIGHT_CASE, first_free_flap

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def case_mesh() -> tuple[int, int]:
    data = tomllib.loads(FREE_FLIGHT_CASE.read_text())
    return data["aerodynamics"]["n_chord"], data["aerodynamics"]["n_span"]


@pytest.fixture(scope="module")
def reference() -> dict[str, float]:
    return first_free_flap()


def test_free_flight_converges_with_the_step(reference) -> None:
    fine = first_free_flap(**{"time.steps_per_flap": 200})
    for when in ("half", "end"):
        assert fine[f"theta_{when}"] == pytest.approx(reference[f"theta_{when}"], abs=0.05)
        assert fine[f"dy_{when}"] == pytest.approx(reference[f"dy_{when}"], abs=2e-3)


def test_free_flight_mesh_refinement(reference, case_mesh) -> None:
    nc, ns = case_mesh
    coarse = first_free_flap(**{"aerodynamics.n_chord": 2 * nc // 3,
                                 "aerodynamics.n_span": 2 * ns // 3})
    fine = first_free_flap(**{"aerodynamics.n_chord": 3 * nc // 2,
                               "aerodynamics.n_span": 3 * ns // 2})
    # the pitch at T/2 converges (the differences shrink at least as fast as first order in
    # the panel size, ratio 1/1.5); the height at T/2 and T is converged to 2 mm
    d_coarse = abs(reference["theta_half"] - coarse["theta_half"])
    d_fine = abs(fine["theta_half"] - reference["theta_half"])
    assert d_fine < 0.75 * d_coarse
    assert d_fine < 0.1
    for when in ("half", "end"):
        assert fine[f"dy_{when}"] == pytest.approx(reference[f"dy_{when}"], abs=2e-3)
