"""Issue 13 item 5 on the converged resolution (step): the first free flap of
cases/yokoyama2013_free_flight.toml on 12 x 24 panels at 200 steps per flap changes by less
than 0.05 rad in theta_t(T) and 2 mm in y_t(T) when the step halves (400 steps per flap).

Slow (about 14 CPU minutes: 105 + 718 s measured).
The finer mesh is in test_simulate_free_flight_converged_mesh.py: two files, so that pytest-xdist's
``--dist loadfile`` runs the two long flights on different workers.
"""

import pytest
from simulate_helpers import assert_converged_free_flight

pytestmark = pytest.mark.slow


def test_free_flight_converged_with_the_step() -> None:
    assert_converged_free_flight({"time.steps_per_flap": 400})
