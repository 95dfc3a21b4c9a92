"""With aerodynamics: the change of mechanical energy equals the work of all generalized forces.

``d(K + V)/dt = qd . (tau_air + tau_cont + tau_extra)`` holds at every instant of the exact
motion (``M qdd + h = tau``, ``h`` with gravity). The loop records both sides; integrating the
powers (trapezoid rule) over the run must give the energy change up to the integration errors:
O(dt^2) for the quadrature and for AB2, so the mismatch must shrink about 4x when dt halves.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import trapezoid
from simulate_helpers import make_loop


def _balance(loop, steps):
    loop.start(0.0)
    loop.run(steps)
    t = np.array([r.t for r in loop.records])
    qd = np.array([r.qd for r in loop.records])
    tau = np.array([r.tau_air + r.tau_cont + r.tau_extra for r in loop.records])
    model = loop.system.full_model
    e = np.array([model.mechanical_energy(r.q, r.qd) for r in loop.records])
    work = trapezoid(np.sum(tau * qd, axis=1), t)
    scale = trapezoid(np.abs(np.sum(tau * qd, axis=1)), t)
    return abs((e[-1] - e[0]) - work) / scale


def test_simulate_prescribed_energy_balance_vlm(butterfly_b, kinematics_b) -> None:
    """Prescribed run (all coordinates given) with the vortex lattice: quadrature error only."""
    errs = [_balance(make_loop(butterfly_b, kinematics_b, aero="vlm", steps=n), n // 4)
            for n in (40, 80)]
    assert errs[1] < 2e-3, errs  # relative to the total |power| integrated over T/4
    assert errs[0] / errs[1] > 3.0, errs


def test_simulate_free_flight_energy_balance_quasi_steady(butterfly_b, kinematics_b) -> None:
    """Free thorax (AB2) with quasi-steady loads: converges at second order."""
    errs = [_balance(make_loop(butterfly_b, kinematics_b, aero="quasi_steady", free=range(6),
                               steps=n), n // 2) for n in (100, 200)]
    assert errs[1] < 2e-3, errs
    assert errs[0] / errs[1] > 3.0, errs
