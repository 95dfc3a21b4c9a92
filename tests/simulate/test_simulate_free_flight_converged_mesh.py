"""Issue 13 item 5 on the converged resolution (mesh): the first free flap of
cases/yokoyama2013_free_flight.toml on 12 x 24 panels at 200 steps per flap changes by less
than 0.05 rad in theta_t(T) and 2 mm in y_t(T) on a 1.5 times finer mesh (18 x 36 panels).

Slow (about 6 CPU minutes: 105 + 246 s measured).
The halved step is in test_simulate_free_flight_converged_step.py: two files, so that pytest-xdist's
``--dist loadfile`` runs the two long flights on different workers.
"""

import pytest
from simulate_helpers import assert_converged_free_flight

pytestmark = pytest.mark.slow


def test_free_flight_converged_with_the_mesh() -> None:
    assert_converged_free_flight({"aerodynamics.n_chord": 18, "aerodynamics.n_span": 36})
