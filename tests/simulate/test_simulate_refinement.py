"""Free flight with AB2 at the aerodynamic step: second-order convergence when dt halves.

Quasi-steady aerodynamics (no added-mass term, so the plain explicit coupling is used). The
thorax state after a quarter flap from three steps; Richardson's ratio of successive
differences is 2^p, p the observed order. (Over half a flap the released butterfly pitches up
past 2 rad and the quasi-steady loads meet the stroke reversal, where their angle-of-attack
law is not smooth: the observed order there drops to 0.9, a property of the model's loads,
not of the integrator.)
"""

from __future__ import annotations

import numpy as np
from simulate_helpers import make_loop


def test_simulate_free_flight_ab2_second_order(butterfly_b, kinematics_b) -> None:
    ends = []
    for steps in (100, 200, 400):
        loop = make_loop(butterfly_b, kinematics_b, aero="quasi_steady", free=range(6),
                         steps=steps)
        loop.start(0.0)
        loop.run(steps // 4)
        ends.append(loop.q[:6].copy())
    d1 = np.linalg.norm(ends[0] - ends[1])
    d2 = np.linalg.norm(ends[1] - ends[2])
    order = np.log2(d1 / d2)
    assert 1.7 < order < 2.5, (d1, d2, order)
    # Richardson error estimate of the finest run, d2 / (2^2 - 1), below 1% of the excursion
    excursion = np.linalg.norm(ends[2] - np.array([0.0, 0.0, 0.0, 0.0, 0.35, 0.0]))
    assert d2 / 3.0 < 1e-2 * excursion, (d2, excursion)
