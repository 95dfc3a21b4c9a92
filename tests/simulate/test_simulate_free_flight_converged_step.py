"""Issue 13 item 5 on the converged resolution, the step: the first free flap of
cases/yokoyama2013_free_flight.toml on 12 x 24 panels at 200 steps per flap changes by less
than 0.05 rad in theta_t(T) and 2 mm in y_t(T) when the step halves (400 steps per flap).

Slow (about 14 CPU minutes: 105 + 718 s measured). The finer mesh is in
test_simulate_free_flight_converged_mesh.py: two files, so that pytest-xdist's
``--dist loadfile`` puts the two long flights on different workers.
"""

from __future__ import annotations

import pytest
from simulate_helpers import CONVERGED_FREE_FLIGHT, first_free_flap

pytestmark = pytest.mark.slow


def test_free_flight_converged_with_the_step() -> None:
    base = first_free_flap(**CONVERGED_FREE_FLIGHT)
    finer = first_free_flap(**{**CONVERGED_FREE_FLIGHT, "time.steps_per_flap": 400})
    assert finer["theta_end"] == pytest.approx(base["theta_end"], abs=0.05)
    assert finer["dy_end"] == pytest.approx(base["dy_end"], abs=2e-3)
