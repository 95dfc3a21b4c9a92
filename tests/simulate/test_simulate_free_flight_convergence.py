"""Convergence of the shipped free flight (cases/yokoyama2013_free_flight.toml) in the step and
the mesh, through its first free flap.

Slow (free flights on 6 x 12 to 18 x 36 panels per wing): CI's second step. What holds and
what does not is measured in docs/aerodynamics.md ("Free flight of individual B" and "The
first free flap: convergence and causes"): on the case mesh the step no longer matters (pitch
at T within 0.05 rad, height within 2 mm from 100 to 200 steps per flap); with the mesh the
pitch converges at first order only (0.09 and 0.06 rad at T/2 for 4 x 8 -> 6 x 12 -> 9 x 18)
while the height is converged to 2 mm. On 12 x 24 panels at 200 steps per flap the flight meets
the issue's convergence target at T (0.05 rad, 2 mm) for a halved step and a 1.5 times finer
mesh.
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


#: The resolution on which the first free flap (normal leading edge) meets the convergence
#: target: 12 x 24 panels per wing, 200 steps per flap (docs/aerodynamics.md, "The first free
#: flap: convergence and causes"; the case's 6 x 12 at 100 steps is 0.4 rad away from it).
CONVERGED = {"aerodynamics.n_chord": 12, "aerodynamics.n_span": 24, "time.steps_per_flap": 200}


def test_free_flight_converges_on_12_by_24_panels() -> None:
    # issue 13 item 5: theta_t and y_t at T change by < 0.05 rad and < 2 mm when the step halves
    # and when the mesh is 1.5 times finer each way. Measured (main at 494aa50): 4.796 rad,
    # -27.50 mm; 18 x 36 panels 4.808 rad, -26.88 mm; 400 steps per flap 4.793 rad, -26.36 mm.
    # About 18 CPU minutes (105 + 246 + 718 s measured), most of it the 400-step flight
    base = first_free_flap(**CONVERGED)
    finer_mesh = first_free_flap(**{**CONVERGED, "aerodynamics.n_chord": 18,
                                    "aerodynamics.n_span": 36})
    finer_step = first_free_flap(**{**CONVERGED, "time.steps_per_flap": 400})
    for finer in (finer_mesh, finer_step):
        assert finer["theta_end"] == pytest.approx(base["theta_end"], abs=0.05)
        assert finer["dy_end"] == pytest.approx(base["dy_end"], abs=2e-3)
