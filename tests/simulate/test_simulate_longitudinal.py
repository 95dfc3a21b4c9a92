"""A symmetric 15-DOF run equals the 7-DOF longitudinal run (same loop, same aerodynamics)."""

from __future__ import annotations

import numpy as np
import pytest
from simulate_helpers import make_loop


@pytest.mark.parametrize("aero", ["quasi_steady", "vlm"])
def test_simulate_symmetric_15dof_equals_7dof(butterfly_b, kinematics_b, aero) -> None:
    steps = 60
    # the runs' added-mass stabilization: without it the explicit coupling's lateral
    # (antisymmetric) mode grows from round-off by a factor -2.7 per step with these wings
    stab = "lattice" if aero == "vlm" else None
    full = make_loop(butterfly_b, kinematics_b, aero=aero, free=range(6), steps=steps,
                     added_mass=stab)
    lon = make_loop(butterfly_b, kinematics_b, aero=aero, free=range(3), steps=steps,
                    longitudinal=True, added_mass=stab)
    full.start(0.0)
    lon.start(0.0)
    full.run(steps // 3)
    lon.run(steps // 3)
    q15 = np.array([r.q for r in full.records])
    q7 = np.array([lon.system.to_full(r.q, r.qd)[0] for r in lon.records])
    assert np.abs(q15[-1, 4] - q15[0, 4]) > 0.02  # the thorax did pitch
    # lateral coordinates stay zero by symmetry, up to round-off: the vortex-lattice kernels
    # (fastmath, parallel sums) are symmetric only to ~1e-15 relative, which the 15-DOF
    # model's lateral dynamics then carry (1e-10 after T/3)
    tol = 1e-12 if aero == "quasi_steady" else 1e-8
    np.testing.assert_allclose(q15[:, [2, 3, 5]], 0.0, atol=tol)
    np.testing.assert_allclose(q15, q7, rtol=0, atol=tol)
    f15 = np.array([r.force for r in full.records])
    f7 = np.array([r.force for r in lon.records])
    # forces: measured 2.3e-8 of the largest for the vortex lattice (the symmetric free wake
    # amplifies round-off, ~1e3 per flap); 1e-7 leaves room, far below any physical effect
    force_tol = 1e-12 if aero == "quasi_steady" else 1e-7
    np.testing.assert_allclose(f15, f7, rtol=0, atol=force_tol * np.abs(f15).max())
